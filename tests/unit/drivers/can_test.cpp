// CAN: candump -L parsing (every frame kind, damage), signal extraction (both byte orders, signed),
// odometry decoding (tachometer wrap, direction, implausible values, order), the candump replay and
// the odometry source around it, error frame classes.
#include <gtest/gtest.h>

#include <fstream>
#include <thread>

#include "firmware/can/can_bus.hpp"
#include "firmware/can/candump.hpp"
#include "tests/support/child_process.hpp"
#include "tests/support/test_env.hpp"

namespace tg::can {
namespace {

TEST(Candump, ParsesEveryFrameKind) {
  std::string iface;
  auto f = parse_candump_line("(1436509052.249713) vcan0 123#DEADBEEF", &iface);
  ASSERT_TRUE(f);
  EXPECT_EQ(iface, "vcan0");
  EXPECT_EQ(f->id, 0x123U);
  EXPECT_FALSE(f->extended);
  EXPECT_EQ(f->len, 4);
  EXPECT_EQ(f->data[0], 0xDE);
  EXPECT_EQ(f->timestamp_ns, 1436509052249713000);
  f = parse_candump_line("(0.000001) can0 1ABCDEF0#0102");
  ASSERT_TRUE(f);
  EXPECT_TRUE(f->extended);
  EXPECT_EQ(f->id, 0x1ABCDEF0U);
  f = parse_candump_line("(1.5) can0 7FF#R");
  ASSERT_TRUE(f);
  EXPECT_TRUE(f->rtr);
  f = parse_candump_line("(2.0) can0 20000040#0000000000000000");  // bus-off error frame
  ASSERT_TRUE(f);
  EXPECT_TRUE(f->error);
  EXPECT_TRUE(classify_error(*f).bus_off);
  f = parse_candump_line("(3.0) can0 123##1" + std::string(24, 'A'));  // CAN FD, 12 bytes
  ASSERT_TRUE(f);
  EXPECT_TRUE(f->fd);
  EXPECT_EQ(f->len, 12);
  f = parse_candump_line("(4.0) can0 123#");  // no data
  ASSERT_TRUE(f);
  EXPECT_EQ(f->len, 0);
}

TEST(Candump, DamagedLinesAreRejectedWithAReason) {
  std::string why;
  for (const char* bad : {"", "garbage", "(1.0 can0 123#00", "(x.0) can0 123#00", "(1.0) can0", "(1.0) can0 12#00",
                          "(1.0) can0 800#00", "(1.0) can0 123#0G", "(1.0) can0 123#000", "(1.0) can0 123#000000000000000000",
                          "(1.0) can0 5FFFFFFF#00", "(1.0123456789) can0 123#00", "(11700000000.0) can0 123#00"}) {
    EXPECT_FALSE(parse_candump_line(bad, nullptr, &why)) << bad;
    EXPECT_FALSE(why.empty()) << bad;
  }
}

TEST(Candump, FormatThenParseRoundTrips) {
  CanFrame f;
  f.id = 0x181;
  f.len = 8;
  for (int i = 0; i < 8; ++i) f.data[static_cast<size_t>(i)] = static_cast<uint8_t>(i * 17);
  f.timestamp_ns = 1'700'000'000'123'456'000;
  const auto g = parse_candump_line(format_candump_line(f, "can0"));
  ASSERT_TRUE(g);
  EXPECT_EQ(g->id, f.id);
  EXPECT_EQ(g->data, f.data);
  EXPECT_EQ(g->timestamp_ns, f.timestamp_ns);
}

TEST(Signals, LittleAndBigEndianSignedAndScaled) {
  CanFrame f;
  f.len = 8;
  f.data = {0x34, 0x12, 0xFE, 0xFF, 0x80, 0x01, 0, 0};
  SignalSpec s;
  s.present = true;
  s.start_bit = 0;
  s.length_bits = 16;
  EXPECT_EQ(*extract_raw(f, s), 0x1234U);
  s.start_bit = 16;
  s.is_signed = true;
  EXPECT_DOUBLE_EQ(*extract(f, s), -2.0);
  s.scale = 0.5;
  s.offset = 10;
  EXPECT_DOUBLE_EQ(*extract(f, s), 9.0);
  // Motorola: 16 bits from the MSB at bit 39 (byte 4 bit 7): bytes 4,5 read big-endian = 0x8001.
  SignalSpec b;
  b.present = true;
  b.little_endian = false;
  b.start_bit = 39;
  b.length_bits = 16;
  EXPECT_EQ(*extract_raw(f, b), 0x8001U);
  b.start_bit = 63;  // beyond the frame's 8 bytes
  EXPECT_FALSE(extract_raw(f, b));
  s.start_bit = 60;  // 60 + 16 > 64
  EXPECT_FALSE(extract(f, s));
}

// The reference layout of firmware/can/README.md: id 0x181, tachometer u32 at bit 0, speed u16 at
// bit 32 (0.001 m/s), direction 2 bits at bit 48 (1 forward, 2 reverse).
OdometryLayout reference_layout(int tacho_bits = 32) {
  OdometryLayout l;
  l.pulses = {0x181, false, 0, tacho_bits, true, false, 1.0, 0.0, true};
  l.speed = {0x181, false, 32, 16, true, false, 0.001, 0.0, true};
  l.direction = {0x181, false, 48, 2, true, false, 1.0, 0.0, true};
  l.pulses_per_m = 100;
  l.start_chainage_m = 1000;
  return l;
}

CanFrame frame(int64_t t_ns, uint32_t pulses, double speed_m_s, int direction) {
  CanFrame f;
  f.id = 0x181;
  f.len = 8;
  for (int i = 0; i < 4; ++i) f.data[static_cast<size_t>(i)] = static_cast<uint8_t>(pulses >> (8 * i));
  const auto v = static_cast<uint16_t>(speed_m_s * 1000);
  f.data[4] = static_cast<uint8_t>(v);
  f.data[5] = static_cast<uint8_t>(v >> 8);
  f.data[6] = static_cast<uint8_t>(direction);
  f.timestamp_ns = t_ns;
  return f;
}

TEST(OdometryDecoderTest, TachometerIntegratesChainageBothWaysAndThroughWrap) {
  OdometryDecoder d(reference_layout(16));
  int64_t t = 1'000'000'000;
  uint32_t pulses = 65000;  // near the 16-bit wrap
  for (int i = 0; i < 100; ++i, t += 20'000'000) {
    d.add(frame(t, pulses & 0xffff, 5.0, 1));
    pulses += 10;  // 10 pulses / 20 ms = 0.1 m / 20 ms = 5 m/s
  }
  auto m = d.latest();
  ASSERT_TRUE(m);
  EXPECT_NEAR(m->chainage_m, 1000 + 99 * 0.1, 1e-9);
  EXPECT_EQ(static_cast<int>(m->direction), static_cast<int>(tg::odometry::DIRECTION_FORWARD));
  EXPECT_DOUBLE_EQ(m->speed_m_s, 5.0);
  EXPECT_EQ(d.counters().wraps, 1);
  for (int i = 0; i < 50; ++i, t += 20'000'000) {
    d.add(frame(t, pulses & 0xffff, 5.0, 2));
    pulses += 10;
  }
  m = d.latest();
  EXPECT_NEAR(m->chainage_m, 1000 + 99 * 0.1 - 50 * 0.1, 1e-9);
  EXPECT_EQ(static_cast<int>(m->direction), static_cast<int>(tg::odometry::DIRECTION_REVERSE));
  d.add(frame(t, pulses & 0xffff, 0.0, 0));
  EXPECT_EQ(static_cast<int>(d.latest()->direction), static_cast<int>(tg::odometry::DIRECTION_STANDSTILL));
}

TEST(OdometryDecoderTest, ImplausibleAndOutOfOrderFramesAreCounted) {
  OdometryDecoder d(reference_layout());
  d.add(frame(1'000'000'000, 0, 1.0, 1));
  d.add(frame(1'020'000'000, 1'000'000, 1.0, 1));  // 10 km in 20 ms
  EXPECT_EQ(d.counters().implausible, 1);
  EXPECT_FALSE(d.latest()->valid);
  EXPECT_DOUBLE_EQ(d.latest()->chainage_m, 1000);
  d.add(frame(1'010'000'000, 1'000'001, 1.0, 1));  // older than the previous frame
  EXPECT_EQ(d.counters().out_of_order, 1);
  d.add(frame(1'040'000'000, 1'000'003, 1.0, 1));  // back to normal
  EXPECT_TRUE(d.latest()->valid);
  EXPECT_NEAR(d.latest()->chainage_m, 1000.03, 1e-9);  // from the last in-order count (the late frame is dropped)
  CanFrame short_frame = frame(1'060'000'000, 0, 0, 0);
  short_frame.len = 3;
  d.add(short_frame);
  EXPECT_GE(d.counters().implausible, 2);
  CanFrame other = frame(1'070'000'000, 0, 0, 0);
  other.id = 0x300;
  EXPECT_FALSE(d.add(other));
}

TEST(CandumpReplayTest, ReplaysALogIntoOdometry) {
  const std::string dir = test::temp_dir("tg-candump");
  const std::string log = dir + "/drive.log";
  {
    std::ofstream out(log);
    for (int i = 0; i <= 200; ++i) {
      out << format_candump_line(frame(1'700'000'000'000'000'000 + i * 10'000'000LL, static_cast<uint32_t>(i * 5), 5.0, 1), "can0") << "\n";
      if (i == 100) out << "this line is not a frame\n";
    }
  }
  CandumpConfig c{log, false, true, false};
  auto source = std::make_unique<CanOdometrySource>("candump", std::make_unique<CandumpReplay>(c), reference_layout());
  ASSERT_TRUE(test::wait_until([&] { return source->decoder_counters().frames == 201; }, std::chrono::seconds(5)));
  const auto m = source->sample(0);
  ASSERT_TRUE(m);
  EXPECT_NEAR(m->chainage_m, 1000 + 200 * 5 / 100.0, 1e-9);
  EXPECT_EQ(m->timestamp_ns, 1'700'000'000'000'000'000 + 200 * 10'000'000LL);
  EXPECT_EQ(m->source, "candump");
  EXPECT_FALSE(source->sample(0));  // each sample once
  EXPECT_EQ(source->bus_counters().malformed, 1);
  EXPECT_THROW(CandumpReplay(CandumpConfig{dir + "/missing.log", false, true, false}), std::runtime_error);
}

TEST(SocketCan, WithoutCanInTheKernelTheBusReportsWhy) {
  SocketCanBus bus(SocketCanConfig{"can0", {{0x181, false}}, 10});
  if (bus.open()) GTEST_SKIP() << "this kernel has CAN: the failure path is not reachable here";
  EXPECT_FALSE(bus.counters().last_problem.empty());
  EXPECT_FALSE(bus.read(20));  // no frame, no crash, retried later
}

}  // namespace
}  // namespace tg::can

namespace tg::can {
namespace {

TEST(ArmDecoderTest, RetractionsStateAndHeartbeatFromTheirSignals) {
  ArmLayout l;
  l.present = true;
  for (int a = 0; a < 4; ++a) l.retraction_mm[static_cast<size_t>(a)] = {0x281, false, 16 * a, 16, true, true, 0.1, 0.0, true};
  l.controller_state = {0x282, false, 0, 8, true, false, 1.0, 0.0, true};
  l.heartbeat = {0x282, false, 8, 16, true, false, 1.0, 0.0, true};
  ArmDecoder d(l);
  CanFrame f;
  f.id = 0x281;
  f.len = 8;
  const int16_t tenths[4] = {1000, -5, 0, 32767};  // 100 mm, -0.5 mm, 0, 3276.7 mm (beyond 2000: implausible)
  for (int a = 0; a < 4; ++a) {
    f.data[static_cast<size_t>(2 * a)] = static_cast<uint8_t>(tenths[a]);
    f.data[static_cast<size_t>(2 * a + 1)] = static_cast<uint8_t>(static_cast<uint16_t>(tenths[a]) >> 8);
  }
  f.timestamp_ns = 5;
  ASSERT_TRUE(d.add(f));
  auto s = d.latest();
  ASSERT_TRUE(s);
  EXPECT_EQ(s->retraction_mm[0], 100);
  EXPECT_EQ(s->retraction_mm[1], -1);  // -0.5 rounds away from zero
  EXPECT_EQ(s->retraction_mm[3], 0);   // refused
  EXPECT_EQ(d.implausible(), 1);
  EXPECT_EQ(static_cast<int>(s->controller_state), static_cast<int>(tg::arm_state::CONTROLLER_UNKNOWN));
  CanFrame g;
  g.id = 0x282;
  g.len = 3;
  g.data = {1, 0x34, 0x12};
  g.timestamp_ns = 6;
  ASSERT_TRUE(d.add(g));
  s = d.latest();
  EXPECT_EQ(static_cast<int>(s->controller_state), static_cast<int>(tg::arm_state::CONTROLLER_MOVING));
  EXPECT_EQ(s->controller_heartbeat, 0x1234);
  EXPECT_TRUE(s->link_ok);
  EXPECT_EQ(s->timestamp_ns, 6);
  g.data[0] = 9;  // not a CONTROLLER_* code
  d.add(g);
  EXPECT_EQ(static_cast<int>(d.latest()->controller_state), static_cast<int>(tg::arm_state::CONTROLLER_UNKNOWN));
}

}  // namespace
}  // namespace tg::can
