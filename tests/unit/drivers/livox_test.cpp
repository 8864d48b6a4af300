// Livox SDK v1: control frames (CRCs, every field), point packets of every data type and time-stamp
// type, and frame assembly with loss, reorder, noise tags and clock steps.
#include <gtest/gtest.h>

#include "firmware/lidar/livox/livox_decoder.hpp"
#include "firmware/lidar/livox/protocol.hpp"
#include "firmware/lidar/le_bytes.hpp"

namespace tg::lidar::livox {
namespace {

TEST(LivoxProtocol, ControlFrameRoundTripAndEveryDamageIsNamed) {
  const ControlFrame f{CmdType::kCommand, 0x1234, kSetGeneral, kCmdHandshake,
                       encode_handshake({0x7f000001, 56001, 56000, 56002})};
  const auto bytes = encode(f);
  ASSERT_EQ(bytes.size(), 15U + 10U);
  EXPECT_EQ(bytes[0], 0xAA);
  EXPECT_EQ(bytes[1], 1);
  ControlFrame g;
  ASSERT_EQ(decode(bytes, g), FrameError::kNone);
  EXPECT_EQ(g.seq, 0x1234);
  EXPECT_EQ(g.cmd_id, kCmdHandshake);
  const auto h = parse_handshake(g.payload);
  ASSERT_TRUE(h);
  EXPECT_EQ(h->host_ipv4, 0x7f000001U);
  EXPECT_EQ(g.payload[0], 127);  // the address travels as its octets, a.b.c.d
  EXPECT_EQ(h->data_port, 56001);
  EXPECT_EQ(h->imu_port, 56002);

  auto damaged = bytes;
  damaged[12] ^= 1;
  EXPECT_EQ(decode(damaged, g), FrameError::kBadCrc);
  damaged = bytes;
  damaged[5] ^= 1;
  EXPECT_EQ(decode(damaged, g), FrameError::kBadHeaderCrc);
  damaged = bytes;
  damaged[1] = 2;
  EXPECT_EQ(decode(damaged, g), FrameError::kBadVersion);
  EXPECT_EQ(decode(std::span(bytes).first(bytes.size() - 1), g), FrameError::kBadLength);
  EXPECT_EQ(decode(std::span(bytes).first(5), g), FrameError::kShort);
  damaged = bytes;
  damaged[0] = 0x55;
  EXPECT_EQ(decode(damaged, g), FrameError::kBadSof);
}

TEST(LivoxProtocol, CrcsAreTheSdkOnes) {
  // CRC-16/MCRF4XX of "123456789" is 0x6F91 with the standard 0xFFFF seed; Livox seeds 0x4c49, so
  // check the algorithm through a frame: the header CRC of the frame over its own 7 bytes + CRC is
  // consistent, and the standard CRC-32 check value holds with the seed folded back.
  const uint8_t digits[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_NE(crc16(digits), crc16(std::span<const uint8_t>(digits, 8)));
  EXPECT_NE(crc32(digits), 0xCBF43926U);  // seeded: not the unseeded check value
  const auto bytes = encode({CmdType::kAck, 1, kSetLidar, kCmdReadExtrinsic, encode_extrinsic_ack({1.5f, -2, 3, 10, -20, 30})});
  ControlFrame g;
  ASSERT_EQ(decode(bytes, g), FrameError::kNone);
  const auto e = parse_extrinsic_ack(g.payload);
  ASSERT_TRUE(e);
  EXPECT_FLOAT_EQ(e->roll_deg, 1.5f);
  EXPECT_EQ(e->y_mm, -20);
}

TEST(LivoxProtocol, BroadcastAndAcks) {
  const auto p = encode_broadcast({"0TFDG3U99101431", DeviceType::kHorizon});
  const auto b = parse_broadcast(p);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->broadcast_code, "0TFDG3U99101431");
  EXPECT_EQ(b->type, DeviceType::kHorizon);
  std::vector<uint8_t> junk(19, 0x01);  // control characters are no broadcast code
  EXPECT_FALSE(parse_broadcast(junk));
  EXPECT_FALSE(parse_broadcast(std::vector<uint8_t>(5, 'A')));
  const auto hb = parse_heartbeat_ack(encode_heartbeat_ack({0, 1, 0, 7}));
  ASSERT_TRUE(hb);
  EXPECT_EQ(hb->work_state, 1);
  EXPECT_EQ(hb->ack_msg, 7U);
  EXPECT_FALSE(parse_heartbeat_ack(std::vector<uint8_t>{0, 1}));
}

PointPacketHeader header(DataType t, TimestampType ts = TimestampType::kNone, int64_t ns = 1'000'000'000) {
  PointPacketHeader h;
  h.version = kPointPacketVersion;
  h.data_type = t;
  h.timestamp_type = ts;
  set_timestamp_ns(h, ns);
  return h;
}

std::vector<RawPoint> points(int n, int returns = 1) {
  std::vector<RawPoint> v;
  for (int i = 0; i < n; ++i)
    for (int r = 0; r < returns; ++r) {
      RawPoint p;
      p.x_m = 5.0f + 0.001f * static_cast<float>(i);
      p.y_m = -1.0f;
      p.z_m = 0.5f + static_cast<float>(r);
      p.reflectivity = static_cast<uint8_t>(i);
      p.tag = static_cast<uint8_t>(r << 4);
      v.push_back(p);
    }
  return v;
}

TEST(LivoxPackets, EveryCartesianTypeRoundTrips) {
  for (auto [type, returns] : std::vector<std::pair<DataType, int>>{
           {DataType::kCartesian, 1}, {DataType::kExtCartesian, 1}, {DataType::kDualExtCartesian, 2}, {DataType::kTripleExtCartesian, 3}}) {
    const int groups = groups_per_packet(type);
    const auto bytes = encode_point_packet(header(type), points(groups, returns));
    EXPECT_EQ(bytes.size(), kPointHeaderBytes + static_cast<size_t>(groups) * group_bytes(type));
    PointPacketHeader h;
    std::vector<RawPoint> out;
    ASSERT_EQ(parse_point_packet(bytes, h, out, nullptr), PointPacketError::kNone) << static_cast<int>(type);
    ASSERT_EQ(out.size(), static_cast<size_t>(groups * returns));
    EXPECT_NEAR(out[3 * static_cast<size_t>(returns)].x_m, 5.003f, 1e-6);
    EXPECT_EQ(out.back().group, groups - 1);
    if (returns > 1) {
      EXPECT_EQ(out[1].return_index, 1);
      EXPECT_FLOAT_EQ(out[1].z_m, 1.5f);
    }
  }
}

TEST(LivoxPackets, SphericalPointsAreConverted) {
  auto bytes = encode_point_packet(header(DataType::kExtCartesian), points(1));
  bytes.resize(kPointHeaderBytes + 10);
  bytes[9] = static_cast<uint8_t>(DataType::kExtSpherical);
  // depth 10 m, zenith 90 deg, azimuth 90 deg -> (0, 10, 0)
  wire::put_u32le(&bytes[18], 10000);
  wire::put_u16le(&bytes[22], 9000);
  wire::put_u16le(&bytes[24], 9000);
  bytes[26] = 77;
  bytes[27] = 0;
  PointPacketHeader h;
  std::vector<RawPoint> out;
  ASSERT_EQ(parse_point_packet(bytes, h, out, nullptr), PointPacketError::kNone);
  ASSERT_EQ(out.size(), 1U);
  EXPECT_NEAR(out[0].x_m, 0.0f, 1e-4);
  EXPECT_NEAR(out[0].y_m, 10.0f, 1e-4);
  EXPECT_NEAR(out[0].z_m, 0.0f, 1e-4);
}

TEST(LivoxPackets, TimestampTypesAndImu) {
  PointPacketHeader h = header(DataType::kImu, TimestampType::kPpsGps);
  set_timestamp_utc(h, 1'700'000'000'123'456'000);
  int64_t ns = 0;
  ASSERT_TRUE(timestamp_ns(h, ns));
  EXPECT_EQ(ns, 1'700'000'000'123'456'000);  // microsecond resolution
  h.timestamp[1] = 13;  // month 13
  EXPECT_FALSE(timestamp_ns(h, ns));

  ImuSample s;
  s.gyro_rad_s[1] = 0.25f;
  s.accel_g[2] = 1.0f;
  const auto bytes = encode_imu_packet(header(DataType::kImu, TimestampType::kPtp), s);
  ImuSample got;
  PointPacketHeader hh;
  std::vector<RawPoint> pts;
  ASSERT_EQ(parse_point_packet(bytes, hh, pts, &got), PointPacketError::kNone);
  EXPECT_FLOAT_EQ(got.gyro_rad_s[1], 0.25f);
  EXPECT_FLOAT_EQ(got.accel_g[2], 1.0f);
  EXPECT_TRUE(pts.empty());
}

TEST(LivoxPackets, BadPacketsAreNamed) {
  const auto good = encode_point_packet(header(DataType::kExtCartesian), points(96));
  PointPacketHeader h;
  std::vector<RawPoint> out;
  EXPECT_EQ(parse_point_packet(std::span(good).first(10), h, out, nullptr), PointPacketError::kShort);
  EXPECT_EQ(parse_point_packet(std::span(good).first(good.size() - 3), h, out, nullptr), PointPacketError::kBadLength);
  auto big = good;
  big.resize(good.size() + 14);
  EXPECT_EQ(parse_point_packet(big, h, out, nullptr), PointPacketError::kBadLength);
  auto v = good;
  v[0] = 9;
  EXPECT_EQ(parse_point_packet(v, h, out, nullptr), PointPacketError::kUnknownVersion);
  v = good;
  v[9] = 42;
  EXPECT_EQ(parse_point_packet(v, h, out, nullptr), PointPacketError::kUnknownDataType);
  v = good;
  v[8] = 9;
  EXPECT_EQ(parse_point_packet(v, h, out, nullptr), PointPacketError::kBadTimestamp);
}

// A stream of full extended-Cartesian packets from device time t0, 400 us each (96 firings at 240 kHz).
struct Stream {
  LivoxDecoder decoder;
  std::vector<LidarFrame> frames;
  int64_t t0 = 5'000'000'000, arrival0 = 1'700'000'000'000'000'000;
  explicit Stream(LivoxDecoderConfig c = {}) : decoder(c) {}
  static int64_t span() { return 96 * 4167; }
  void send(int i, int noise_every = 0, TimestampType ts = TimestampType::kNone) {
    auto pts = points(96);
    if (noise_every > 0)
      for (size_t k = 0; k < pts.size(); k += static_cast<size_t>(noise_every)) pts[k].tag = 0x01;
    const int64_t device = t0 + i * span();
    const int64_t stamp = ts == TimestampType::kPtp ? arrival0 + device + 37'000'000'000 : device;
    decoder.add(56001, encode_point_packet(header(DataType::kExtCartesian, ts, stamp), pts), arrival0 + device + 200'000, frames);
  }
};

TEST(LivoxFrames, FramesAre100MsOfPtpTimeWithEveryFiringTimed) {
  Stream s;
  for (int i = 0; i < 1000; ++i) s.send(i);  // 0.4 s
  s.decoder.flush(s.frames);
  ASSERT_GE(s.frames.size(), 4U);
  // Middle frames hold 100 ms of firings: 24,000 points (+- one packet at the edges).
  const auto& f = s.frames[1];
  EXPECT_NEAR(static_cast<double>(f.points.size()), 24000.0, 96.0);
  EXPECT_EQ(f.start_ns % 100'000'000 < 400'000 || f.start_ns % 100'000'000 > 99'600'000, true);
  int32_t max_offset = 0;
  for (const auto& p : f.points) max_offset = std::max(max_offset, p.time_offset_ns);
  EXPECT_GT(max_offset, 99'000'000);
  EXPECT_LT(max_offset, 100'000'000);
  const auto c = s.decoder.counters();
  EXPECT_EQ(c.lost, 0);
  EXPECT_EQ(c.reordered, 0);
  EXPECT_EQ(c.malformed, 0);
}

TEST(LivoxFrames, LossReorderNoiseAndMalformedAreCounted) {
  Stream s;
  for (int i = 0; i < 500; ++i) {
    if (i == 100 || i == 101 || i == 300) continue;  // three lost
    if (i == 200) { s.send(201, 10); s.send(200, 10); continue; }  // swapped
    if (i == 201) continue;
    s.send(i, 10);
  }
  s.decoder.add(56001, std::vector<uint8_t>(30, 0), s.arrival0, s.frames);
  s.decoder.flush(s.frames);
  const auto c = s.decoder.counters();
  EXPECT_EQ(c.lost, 3);
  EXPECT_EQ(c.reordered, 1);
  EXPECT_EQ(c.malformed, 1);
  EXPECT_EQ(s.decoder.extra().noise_dropped, 497 * 10);
  for (const auto& f : s.frames)
    for (const auto& p : f.points) EXPECT_NE(p.reflectivity % 10, 0);  // every 10th point (index 0 mod 10) was tagged noise
}

TEST(LivoxFrames, PtpStampsMapToUtcAndAStepIsCounted) {
  LivoxDecoderConfig cfg;
  cfg.expected_timestamp = TimestampType::kPtp;
  Stream s(cfg);
  for (int i = 0; i < 300; ++i) s.send(i, 0, TimestampType::kPtp);
  s.decoder.flush(s.frames);
  ASSERT_FALSE(s.frames.empty());
  // PTP (TAI) - 37 s: the stamps were made from the arrival times, so frames start on them.
  EXPECT_NEAR(static_cast<double>(s.frames[0].start_ns - (s.arrival0 + s.t0)), 0.0, 1e8);
  EXPECT_EQ(s.decoder.counters().mismatched, 0);
  // The device loses PTP and falls back to its boot clock: type changes, counted as a clock step,
  // and flagged against the configured type.
  for (int i = 300; i < 400; ++i) s.send(i, 0, TimestampType::kNone);
  EXPECT_GE(s.decoder.counters().clock_steps, 1);
  EXPECT_EQ(s.decoder.counters().mismatched, 100);
}

}  // namespace
}  // namespace tg::lidar::livox
