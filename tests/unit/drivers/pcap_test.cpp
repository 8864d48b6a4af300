// The pcap reader on synthetic captures (every link type, fragments, byte orders, damage) and on the
// real Ouster capture.
#include <gtest/gtest.h>

#include <sstream>

#include "firmware/lidar/le_bytes.hpp"
#include "firmware/lidar/pcap/pcap_reader.hpp"
#include "tests/support/test_env.hpp"

namespace tg::pcap {
namespace {

void put_be16(std::vector<uint8_t>& v, size_t at, uint16_t x) {
  v.at(at) = static_cast<uint8_t>(x >> 8);
  v.at(at + 1) = static_cast<uint8_t>(x);
}

std::vector<uint8_t> ipv4_udp(const std::vector<uint8_t>& payload, uint16_t dport, uint16_t id = 1,
                              size_t frag_offset = 0, bool more = false, size_t frag_len = SIZE_MAX,
                              bool with_udp_header = true) {
  std::vector<uint8_t> udp;
  if (with_udp_header) {
    udp.resize(8);
    put_be16(udp, 0, 5000);
    put_be16(udp, 2, dport);
    put_be16(udp, 4, static_cast<uint16_t>(8 + payload.size()));
  }
  udp.insert(udp.end(), payload.begin(), payload.end());
  const size_t n = std::min(frag_len, udp.size());
  std::vector<uint8_t> ip(20 + n, 0);
  ip.at(0) = 0x45;
  put_be16(ip, 2, static_cast<uint16_t>(20 + n));
  put_be16(ip, 4, id);
  put_be16(ip, 6, static_cast<uint16_t>((more ? 0x2000 : 0) | (frag_offset / 8)));
  ip[8] = 64;
  ip[9] = 17;
  ip[12] = 127; ip[15] = 1; ip[16] = 127; ip[19] = 1;
  std::copy(udp.begin(), udp.begin() + static_cast<std::ptrdiff_t>(n), ip.begin() + 20);
  return ip;
}

std::vector<uint8_t> ethernet(const std::vector<uint8_t>& ip, bool vlan = false) {
  std::vector<uint8_t> f(12, 0);
  if (vlan) { f.push_back(0x81); f.push_back(0x00); f.push_back(0x00); f.push_back(0x05); }
  f.push_back(0x08); f.push_back(0x00);
  f.insert(f.end(), ip.begin(), ip.end());
  return f;
}

struct PcapWriter {
  std::string bytes;
  bool big_endian = false;
  void u32(uint32_t v) {
    for (int i = 0; i < 4; ++i) bytes.push_back(static_cast<char>(big_endian ? v >> (24 - 8 * i) : v >> (8 * i)));
  }
  void u16(uint16_t v) {
    for (int i = 0; i < 2; ++i) bytes.push_back(static_cast<char>(big_endian ? v >> (8 - 8 * i) : v >> (8 * i)));
  }
  PcapWriter(uint32_t linktype, bool be = false, bool nano = false) : big_endian(be) {
    u32(nano ? 0xa1b23c4d : 0xa1b2c3d4);
    u16(2); u16(4); u32(0); u32(0); u32(65535); u32(linktype);
  }
  void record(const std::vector<uint8_t>& frame, uint32_t sec, uint32_t frac, int64_t orig = -1) {
    u32(sec); u32(frac); u32(static_cast<uint32_t>(frame.size()));
    u32(static_cast<uint32_t>(orig < 0 ? static_cast<int64_t>(frame.size()) : orig));
    bytes.append(frame.begin(), frame.end());
  }
  PcapReader reader() const { return PcapReader(std::make_unique<std::istringstream>(bytes)); }
};

TEST(Pcap, EthernetVlanAndTimestampsInEitherByteOrder) {
  for (bool be : {false, true}) {
    for (bool nano : {false, true}) {
      PcapWriter w(1, be, nano);
      w.record(ethernet(ipv4_udp({1, 2, 3}, 7502)), 100, 250);
      w.record(ethernet(ipv4_udp({4, 5}, 7503), true), 101, 0);
      auto r = w.reader();
      auto a = r.next();
      ASSERT_TRUE(a);
      EXPECT_EQ(a->dst_port, 7502);
      EXPECT_EQ(a->payload, (std::vector<uint8_t>{1, 2, 3}));
      EXPECT_EQ(a->capture_ns, 100'000'000'000 + (nano ? 250 : 250'000));
      EXPECT_EQ(a->src_ipv4, 0x7f000001U);
      auto b = r.next();
      ASSERT_TRUE(b);
      EXPECT_EQ(b->dst_port, 7503);
      EXPECT_FALSE(r.next());
      EXPECT_EQ(r.counters().datagrams, 2);
    }
  }
}

TEST(Pcap, RawIpCookedAndNullLinkTypes) {
  const auto ip = ipv4_udp({9}, 99);
  std::vector<uint8_t> sll(16, 0);
  sll[14] = 0x08;
  sll.insert(sll.end(), ip.begin(), ip.end());
  std::vector<uint8_t> null = {2, 0, 0, 0};
  null.insert(null.end(), ip.begin(), ip.end());
  for (auto [link, frame] : std::vector<std::pair<uint32_t, std::vector<uint8_t>>>{{101, ip}, {113, sll}, {0, null}}) {
    PcapWriter w(link);
    w.record(frame, 1, 0);
    auto r = w.reader();
    auto d = r.next();
    ASSERT_TRUE(d) << link;
    EXPECT_EQ(d->dst_port, 99);
    EXPECT_EQ(d->payload, std::vector<uint8_t>{9});
  }
}

TEST(Pcap, Ipv4FragmentsAreReassembledInAnyOrder) {
  std::vector<uint8_t> payload(3000);
  for (size_t i = 0; i < payload.size(); ++i) payload[i] = static_cast<uint8_t>(i * 7);
  // The whole UDP datagram (header + payload) split at 1480-byte boundaries.
  std::vector<uint8_t> udp(8);
  put_be16(udp, 0, 1);
  put_be16(udp, 2, 7502);
  put_be16(udp, 4, static_cast<uint16_t>(8 + payload.size()));
  udp.insert(udp.end(), payload.begin(), payload.end());
  auto frag = [&](size_t off, size_t len, bool more) {
    std::vector<uint8_t> part(udp.begin() + static_cast<std::ptrdiff_t>(off),
                              udp.begin() + static_cast<std::ptrdiff_t>(std::min(udp.size(), off + len)));
    return ethernet(ipv4_udp(part, 0, 42, off, more, SIZE_MAX, false));
  };
  PcapWriter w(1);
  w.record(frag(1480, 1480, true), 1, 0);
  w.record(frag(2960, 1480, false), 1, 1);
  w.record(frag(0, 1480, true), 1, 2);
  auto r = w.reader();
  auto d = r.next();
  ASSERT_TRUE(d);
  EXPECT_EQ(d->dst_port, 7502);
  EXPECT_EQ(d->payload, payload);
  EXPECT_EQ(r.counters().fragments, 3);
}

TEST(Pcap, DamageIsCountedNeverFatal) {
  PcapWriter w(1);
  w.record({1, 2, 3}, 1, 0);                                        // runt frame
  auto tcp = ethernet(ipv4_udp({1}, 1));
  tcp[14 + 9] = 6;
  w.record(tcp, 1, 0);                                              // not UDP
  auto bad_len = ethernet(ipv4_udp({1, 2}, 1));
  put_be16(bad_len, 14 + 20 + 4, 200);
  w.record(bad_len, 1, 0);                                          // UDP length beyond the datagram
  w.record(ethernet(ipv4_udp({5, 5, 5}, 1)), 1, 0, 9000);           // cut by the snap length
  w.record(ethernet(ipv4_udp({7}, 1234)), 2, 0);                    // a good one after all that
  auto r = w.reader();
  auto d = r.next();
  ASSERT_TRUE(d);
  EXPECT_EQ(d->dst_port, 1234);
  EXPECT_EQ(r.counters().not_udp, 1);
  EXPECT_EQ(r.counters().malformed, 2);
  EXPECT_EQ(r.counters().cut, 1);

  PcapWriter t(1);
  t.record(ethernet(ipv4_udp({1}, 1)), 1, 0);
  t.bytes.resize(t.bytes.size() - 3);  // file cut mid-record
  auto rt = t.reader();
  EXPECT_FALSE(rt.next());
  EXPECT_TRUE(rt.counters().truncated_file);

  EXPECT_THROW(PcapReader(std::make_unique<std::istringstream>(std::string("\x0a\x0d\x0d\x0a", 4) + std::string(20, '\0'))), PcapError);
  EXPECT_THROW(PcapReader(std::make_unique<std::istringstream>(std::string("short"))), PcapError);
  EXPECT_THROW(PcapReader::open("/nonexistent.pcap"), PcapError);
}

TEST(Pcap, RealOusterCaptureHoldsItsLidarAndImuPackets) {
  const std::string path = test::shared_data("real/ouster_sdk_pcaps/OS-1-128_v2.3.0_1024x10_lb_n3.pcap");
  TG_REQUIRE_SHARED_DATA(path);
  auto r = PcapReader::open(path);
  int lidar = 0, imu = 0;
  int64_t first = 0, last = 0;
  while (auto d = r.next()) {
    if (first == 0) first = d->capture_ns;
    last = d->capture_ns;
    if (d->dst_port == 7502 && d->payload.size() == 8448) ++lidar;
    if (d->dst_port == 7503 && d->payload.size() == 48) ++imu;
  }
  EXPECT_EQ(lidar, 192);
  EXPECT_EQ(imu, 30);
  EXPECT_EQ(first, 1650410295350216000);
  EXPECT_GT(last - first, 290'000'000);
}

}  // namespace
}  // namespace tg::pcap
