// The live "ouster" driver (UdpSource + OusterDecoder) receiving the real capture's packets over
// UDP on loopback, sent at the recorded pace as the sensor sent them; and the "pcap" driver with the
// livox decoder on a capture of Livox packets written here.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <fstream>
#include <thread>

#include "common/clock.hpp"
#include "firmware/lidar/livox/livox_decoder.hpp"
#include "firmware/lidar/ouster/ouster_decoder.hpp"
#include "firmware/lidar/pcap/pcap_reader.hpp"
#include "firmware/lidar/pcap/pcap_replay_source.hpp"
#include "firmware/lidar/udp_source.hpp"
#include "tests/support/test_env.hpp"

namespace tg::lidar {
namespace {

using namespace std::chrono_literals;

TEST(OusterLive, RealPacketsOverUdpBecomeFramesOnPtpTime) {
  const std::string pcap = test::shared_data("real/ouster_sdk_pcaps/OS-1-128_v2.3.0_1024x10_lb_n3.pcap");
  TG_REQUIRE_SHARED_DATA(pcap);
  auto meta = ouster::load_metadata(test::shared_data("real/ouster_sdk_pcaps/OS-1-128_v2.3.0_1024x10.json"));
  std::vector<pcap::UdpDatagram> packets;
  auto reader = pcap::PcapReader::open(pcap);
  while (auto d = reader.next())
    if (d->dst_port == 7502) packets.push_back(std::move(*d));

  // A port of our own (the test may run beside a real sensor's 7502).
  UdpSource source("ouster", std::make_unique<ouster::OusterDecoder>(meta, std::nullopt, 17502),
                   UdpReceiverConfig{"127.0.0.1", 8 << 20}, 200);
  std::thread sensor([&] {
    const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(17502);
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    const auto start = std::chrono::steady_clock::now();
    for (const auto& p : packets) {
      std::this_thread::sleep_until(start + std::chrono::nanoseconds(p.capture_ns - packets.front().capture_ns));
      ::sendto(fd, p.payload.data(), p.payload.size(), 0, reinterpret_cast<sockaddr*>(&to), sizeof to);
    }
    ::close(fd);
  });
  std::vector<LidarFrame> frames;
  const auto end = std::chrono::steady_clock::now() + 5s;
  while (frames.size() < 3 && std::chrono::steady_clock::now() < end)
    if (auto f = source.next_frame(100)) frames.push_back(std::move(*f));
  sensor.join();
  ASSERT_EQ(frames.size(), 3U);
  const int expected_points[3] = {107647, 107357, 107532};  // ouster-sdk's count of returns
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(static_cast<int>(frames[i].points.size()), expected_points[i]);
    // The sensor's clock (seconds since its boot) mapped by arrival: frames are of now.
    EXPECT_LT(std::llabs(clock::now_ns() - frames[i].start_ns), 2'000'000'000LL);
  }
  EXPECT_NEAR(static_cast<double>(frames[2].start_ns - frames[1].start_ns), 1e8, 2e6);
  const auto c = source.counters();
  EXPECT_EQ(c.lost, 0);
  EXPECT_EQ(c.malformed, 0);
  EXPECT_EQ(c.frames, 3);
}

// A minimal pcap writer: Ethernet/IPv4/UDP records.
void write_pcap(const std::string& path, const std::vector<std::pair<int64_t, std::vector<uint8_t>>>& datagrams, uint16_t port) {
  std::ofstream out(path, std::ios::binary);
  auto u32 = [&](uint32_t v) { out.write(reinterpret_cast<const char*>(&v), 4); };
  auto u16 = [&](uint16_t v) { out.write(reinterpret_cast<const char*>(&v), 2); };
  u32(0xa1b23c4d);  // nanosecond stamps
  u16(2);
  u16(4);
  u32(0);
  u32(0);
  u32(65535);
  u32(1);
  for (const auto& [t, payload] : datagrams) {
    std::vector<uint8_t> f(14 + 20 + 8, 0);
    f[12] = 0x08;
    f[14] = 0x45;
    const uint16_t ip_len = static_cast<uint16_t>(20 + 8 + payload.size());
    f[16] = static_cast<uint8_t>(ip_len >> 8);
    f[17] = static_cast<uint8_t>(ip_len);
    f[23] = 17;
    f[36] = static_cast<uint8_t>(port >> 8);
    f[37] = static_cast<uint8_t>(port);
    const uint16_t udp_len = static_cast<uint16_t>(8 + payload.size());
    f[38] = static_cast<uint8_t>(udp_len >> 8);
    f[39] = static_cast<uint8_t>(udp_len);
    f.insert(f.end(), payload.begin(), payload.end());
    u32(static_cast<uint32_t>(t / 1'000'000'000));
    u32(static_cast<uint32_t>(t % 1'000'000'000));
    u32(static_cast<uint32_t>(f.size()));
    u32(static_cast<uint32_t>(f.size()));
    out.write(reinterpret_cast<const char*>(f.data()), static_cast<std::streamsize>(f.size()));
  }
}

TEST(PcapLivox, ReplayOfALivoxCaptureGivesItsFrames) {
  using namespace livox;
  std::vector<std::pair<int64_t, std::vector<uint8_t>>> datagrams;
  const int64_t t0 = 1'700'000'000'000'000'000;
  for (int i = 0; i < 1250; ++i) {  // 0.5 s of a Horizon
    PointPacketHeader h;
    h.version = kPointPacketVersion;
    h.data_type = DataType::kExtCartesian;
    h.timestamp_type = TimestampType::kPtp;
    set_timestamp_ns(h, t0 + 37'000'000'000 + i * 400'000LL);
    std::vector<RawPoint> pts(96);
    for (auto& p : pts) p = {5.0f, 1.0f, 0.5f, 50, 0, 0, 0};
    datagrams.emplace_back(t0 + i * 400'000LL + 300'000, encode_point_packet(h, pts));
  }
  const std::string path = test::temp_dir("tg-pcap-livox") + "/horizon.pcap";
  write_pcap(path, datagrams, 56001);
  PcapReplayConfig cfg;
  cfg.file = path;
  cfg.pace = PcapReplayConfig::Pace::kFast;
  cfg.at_end = PcapReplayConfig::AtEnd::kExit;
  PcapReplaySource source("livox", [] { return std::make_unique<LivoxDecoder>(); }, cfg);
  std::vector<LidarFrame> frames;
  for (int i = 0; i < 100 && !source.finished(); ++i)
    if (auto f = source.next_frame(100)) frames.push_back(std::move(*f));
  ASSERT_TRUE(source.finished());
  // PTP stamps on 100 ms boundaries of PTP time: 0.5 s of packets from a boundary -> 5 frames.
  ASSERT_EQ(frames.size(), 5U);
  for (const auto& f : frames) EXPECT_NEAR(static_cast<double>(f.points.size()), 24000.0, 96.0);
  EXPECT_EQ(frames[0].start_ns, t0);
  EXPECT_EQ(source.counters().lost, 0);
  EXPECT_EQ(source.counters().malformed, 0);
}

}  // namespace
}  // namespace tg::lidar
