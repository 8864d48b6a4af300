// The real 3-frame Ouster capture end to end: tg-head (pcap driver, ouster decoder) -> LCM multicast
// -> tg-host, in a network namespace of its own. Checks what crosses the wire against what the
// capture holds: frame count, points per frame (the vendor SDK's count of returns in each frame),
// and frame times (the sensor's column time stamps, mapped onto the capture's clock).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <tg/heartbeat.hpp>
#include <tg/lidar_chunk.hpp>

#include <atomic>
#include <fstream>
#include <map>
#include <mutex>
#include <regex>
#include <thread>

#include "common/bus.hpp"
#include "firmware/lidar/le_bytes.hpp"
#include "firmware/lidar/pcap/pcap_reader.hpp"
#include "host/ingest/frame_assembler.hpp"
#include "tests/support/child_process.hpp"
#include "tests/support/test_env.hpp"

namespace tg {
namespace {

using namespace std::chrono_literals;

const std::string kPcap = "real/ouster_sdk_pcaps/OS-1-128_v2.3.0_1024x10_lb_n3.pcap";
const std::string kMeta = "real/ouster_sdk_pcaps/OS-1-128_v2.3.0_1024x10.json";

// What the capture holds, read straight from its packets (eUDP header: frame id at byte 2; column
// headers of 12 B at 32 + 524 * c: timestamp u64, measurement id u16).
struct CaptureFrame {
  int frame_id = -1;
  int64_t first_column_ts = INT64_MAX;
  int64_t first_packet_capture_ns = 0;
};
std::vector<CaptureFrame> capture_frames(const std::string& path) {
  auto reader = pcap::PcapReader::open(path);
  std::vector<CaptureFrame> frames;
  while (auto d = reader.next()) {
    if (d->dst_port != 7502) continue;
    const int fid = wire::u16le(d->payload, 2);
    if (frames.empty() || frames.back().frame_id != fid) frames.push_back({fid, INT64_MAX, d->capture_ns});
    for (size_t c = 0; c < 16; ++c)
      frames.back().first_column_ts =
          std::min(frames.back().first_column_ts, static_cast<int64_t>(wire::u64le(d->payload, 32 + 524 * c)));
  }
  return frames;
}

std::string write(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

TEST(OusterReplay, RealCaptureCrossesTheWireWithItsFramesPointsAndTimes) {
  const std::string pcap_path = test::shared_data(kPcap);
  TG_REQUIRE_SHARED_DATA(pcap_path);
  const auto expected = capture_frames(pcap_path);
  ASSERT_EQ(expected.size(), 3U);
  const int expected_points[3] = {107647, 107357, 107532};  // ouster-sdk 1.0.1, returns with range > 0

  const std::string dir = test::temp_dir("tg-ouster-replay");
  std::string host = test::read_file(test::source("deploy/config/demo/host.yaml"));
  host = std::regex_replace(host, std::regex("heads:\\n(  - .*\\n)+"), "heads:\n  - {id: F1, end: A}\n");
  host = std::regex_replace(host, std::regex("modbus:\\n"), "modbus:\n  enabled: false\n");
  const std::string host_cfg = write(dir + "/host.yaml", host);
  const std::string head_cfg = write(dir + "/head.yaml",
                                     "head_id: F1\n"
                                     "lidar:\n"
                                     "  driver: pcap\n"
                                     "  mount: {xyz_m: [0, 0, 4.5], rpy_deg: [0, 0, 0]}\n"
                                     "  pcap:\n"
                                     "    file: " + pcap_path + "\n"
                                     "    decoder: ouster\n"
                                     "    metadata: " + test::shared_data(kMeta) + "\n"
                                     "    pace: recorded\n"
                                     "    timestamps: recorded\n"
                                     "    at_end: exit\n");

  // Our own listener: the frames as any subscriber reassembles them.
  Bus bus{std::string(kDefaultLcmUrl)};
  std::mutex mutex;
  ingest::FrameAssembler assembler;
  std::vector<ingest::AssembledFrame> frames;
  std::atomic<bool> host_alive{false};
  bus.subscribe<tg::lidar_chunk>("TG_LIDAR_F1", [&](const std::string&, const tg::lidar_chunk& c, int64_t now) {
    const std::lock_guard lock(mutex);
    for (auto& f : assembler.add(c, now)) frames.push_back(std::move(f));
  });
  bus.subscribe<tg::heartbeat>("TG_HEARTBEAT_HOST", [&](const std::string&, const tg::heartbeat&, int64_t) { host_alive = true; });
  std::atomic<bool> stop{false};
  std::thread listener([&] {
    while (!stop) bus.handle(20);
  });

  const std::string summary = dir + "/host-summary.json";
  test::ChildProcess tg_host({test::bin("tg-host"), "--config", host_cfg, "--summary-json", summary}, dir + "/host");
  ASSERT_TRUE(test::wait_until([&] { return host_alive.load(); }, 10s)) << tg_host.err();
  test::ChildProcess tg_head({test::bin("tg-head"), "--config", head_cfg}, dir + "/head");
  const auto head_exit = tg_head.wait(20s);  // at_end: exit -> the head stops by itself after the capture
  ASSERT_TRUE(head_exit.has_value()) << "tg-head did not finish the replay\n" << tg_head.err();
  EXPECT_EQ(*head_exit, 0) << tg_head.err();
  std::this_thread::sleep_for(300ms);  // the last chunks in flight; the host releases frames on completion
  ASSERT_EQ(tg_host.stop(), 0) << tg_host.err();
  stop = true;
  listener.join();

  // tg-host: three complete frames, nothing missing or malformed.
  const auto j = nlohmann::json::parse(test::read_file(summary));
  EXPECT_EQ(j["frames_complete"], 3) << j.dump();
  EXPECT_EQ(j["frames_incomplete"], 0) << j.dump();
  EXPECT_EQ(j["chunks_malformed"], 0);
  EXPECT_EQ(j["lcm_malformed"], 0);

  // On the wire: per frame the capture's points and times.
  const std::lock_guard lock(mutex);
  std::string seen;
  for (const auto& [ch, n] : bus.counters()) seen += ch + ": " + std::to_string(n.received) + " received, " + std::to_string(n.malformed) + " malformed; ";
  ASSERT_EQ(frames.size(), 3U) << seen << tg_head.err();
  for (size_t i = 0; i < 3; ++i) {
    const auto& f = frames[i];
    EXPECT_TRUE(f.complete());
    EXPECT_EQ(f.points_expected, expected_points[i]) << "frame " << i;
    EXPECT_EQ(static_cast<int>(f.points.size()), expected_points[i]) << "frame " << i;
    EXPECT_EQ(f.duration_ns, 100'000'000);
    // The first column is measured before its packet leaves: the frame starts at most a packet's
    // duration (1.6 ms) plus capture jitter before the capture saw its first packet.
    const int64_t lead_ns = expected[i].first_packet_capture_ns - f.start_ns;
    EXPECT_GE(lead_ns, 0) << "frame " << i;
    EXPECT_LT(lead_ns, 5'000'000) << "frame " << i;
    if (i > 0) {
      // Frame spacing is the sensor's own; the clock mapping may refine its offset by the capture's
      // delay jitter (it keeps the smallest arrival - stamp seen), which is well under a millisecond.
      EXPECT_NEAR(static_cast<double>(f.start_ns - frames[i - 1].start_ns),
                  static_cast<double>(expected[i].first_column_ts - expected[i - 1].first_column_ts), 1e6);
    }
    int32_t max_offset = 0;
    for (const auto& p : f.points) max_offset = std::max(max_offset, p.time_offset_ns);
    EXPECT_GT(max_offset, 95'000'000);
    EXPECT_LE(max_offset, 100'000'000);
    // Points are in the sensor frame: nothing beyond what the profile can encode, nothing inside the sensor.
    for (const auto& p : f.points) {
      const float r = p.xyz_m.norm();
      ASSERT_GT(r, 0.05f);
      ASSERT_LT(r, 263.0f);  // the profile's largest range: 32767 x 8 mm
    }
  }
}

}  // namespace
}  // namespace tg
