// The Ouster decoder against the real captures of ../shared/data/real/ouster_sdk_pcaps. Reference
// figures (points per frame, column timestamps, XYZ of chosen pixels) were produced with Ouster's
// own SDK (pip ouster-sdk 1.0.1: PcapScanSource + XYZLut on the same files), independently of this code.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "firmware/lidar/ouster/frame_assembler.hpp"
#include "firmware/lidar/pcap/pcap_reader.hpp"
#include "tests/support/test_env.hpp"

namespace tg::lidar::ouster {
namespace {

const std::string kDir = "real/ouster_sdk_pcaps/";

std::vector<std::vector<uint8_t>> lidar_packets(const std::string& pcap_path, int port = 7502) {
  auto reader = pcap::PcapReader::open(pcap_path);
  std::vector<std::vector<uint8_t>> out;
  while (auto d = reader.next())
    if (d->dst_port == port) out.push_back(std::move(d->payload));
  return out;
}

struct Capture {
  const char* pcap;
  const char* json;
  Profile profile;
  int packet_bytes;
  int frames;
  std::vector<int> points;  // per frame, from ouster-sdk
  struct Px { int beam, column; uint32_t range_mm; double x, y, z; };
  std::vector<Px> pixels;   // from ouster-sdk (first frame)
};

const std::vector<Capture>& captures() {
  static const std::vector<Capture> c = {
      {"OS-1-128_v2.3.0_1024x10_lb_n3.pcap", "OS-1-128_v2.3.0_1024x10.json", Profile::kRng15Rfl8Nir8, 8448, 3,
       {107647, 107357, 107532},
       {{66, 100, 29688, -24.6758, 16.4922, -0.6629}, {101, 500, 8144, 7.9112, 0.3885, -1.8558}, {63, 900, 12440, -8.3563, -9.2152, -0.0245}}},
      {"OS-1-32-G_v2.1.1_1024x10.pcap", "OS-1-32-G_v2.1.1_1024x10.json", Profile::kLegacy, 6464, 1, {27310},
       {{13, 100, 13068, -10.5011, 7.7774, -0.0754}, {20, 500, 20424, 20.3967, -0.0100, -1.0177}, {16, 900, 12731, -9.8413, -8.0691, -0.3055}}},
      {"OS-2-128-U1_v2.3.0_1024x10.pcap", "OS-2-128-U1_v2.3.0_1024x10.json", Profile::kRng19Rfl8Sig16Nir16, 24832, 1, {119682},
       {{56, 100, 16537, -13.1635, 10.0041, 0.4128}, {81, 500, 17262, 17.2030, 1.0550, -0.8815}, {64, 900, 15744, -11.7868, -10.4374, 0.0097}}},
      {"OS-0-128-U1_v2.3.0_1024x10.pcap", "OS-0-128-U1_v2.3.0_1024x10.json", Profile::kRng15Rfl8Nir8, 8448, 1, {97299},
       {{60, 100, 15800, -11.4435, 10.8791, 0.6031}, {91, 500, 5688, 5.2151, 1.2072, -1.8812}, {59, 900, 10744, -6.6177, -8.4467, 0.5709}}},
      {"OS-1-64_1024x10_fw20.pcap", "OS-1-64_sensor_config_reduced.json", Profile::kLegacy, 12608, 1, {16749},
       {{31, 100, 1120, -0.9488, 0.5952, 0.0385}, {32, 500, 810, 0.8098, 0.0162, 0.0312}}},
  };
  return c;
}

TEST(OusterMetadata, ReadsEveryRealFileWithItsProfileAndPacketSize) {
  for (const auto& c : captures()) {
    const std::string path = test::shared_data(kDir + c.json);
    TG_REQUIRE_SHARED_DATA(path);
    const Metadata m = load_metadata(path);
    EXPECT_EQ(m.profile, c.profile) << c.json;
    EXPECT_EQ(m.lidar_packet_bytes(), c.packet_bytes) << c.json;
    EXPECT_EQ(m.columns_per_frame, 1024) << c.json;
    EXPECT_DOUBLE_EQ(m.frame_rate_hz, 10.0) << c.json;
    EXPECT_EQ(m.packets_per_frame(), 64) << c.json;
  }
}

TEST(OusterMetadata, NestedLayoutOfNewerFirmwareIsRead) {
  const char* nested = R"({
    "sensor_info": {"prod_line": "OS-1-64", "prod_sn": "992100000001", "initialization_id": 77, "build_rev": "v3.0.1"},
    "config_params": {"lidar_mode": "2048x10", "udp_profile_lidar": "RNG19_RFL8_SIG16_NIR16_DUAL", "udp_port_lidar": 7600,
                      "timestamp_mode": "TIME_FROM_PTP_1588"},
    "lidar_data_format": {"pixels_per_column": 2, "columns_per_packet": 16, "columns_per_frame": 2048, "column_window": [0, 2047]},
    "beam_intrinsics": {"beam_altitude_angles": [1.0, -1.0], "beam_azimuth_angles": [0.5, -0.5],
                        "beam_to_lidar_transform": [1,0,0,15.806, 0,1,0,0, 0,0,1,0, 0,0,0,1]},
    "lidar_intrinsics": {"lidar_to_sensor_transform": [-1,0,0,0, 0,-1,0,0, 0,0,1,36.18, 0,0,0,1]}})";
  const Metadata m = parse_metadata(nested);
  EXPECT_EQ(m.profile, Profile::kRng19Rfl8Sig16Nir16Dual);
  EXPECT_EQ(m.columns_per_frame, 2048);
  EXPECT_EQ(m.udp_port_lidar, 7600);
  EXPECT_EQ(m.initialization_id, 77U);
  EXPECT_EQ(m.timestamp_mode, "TIME_FROM_PTP_1588");
  EXPECT_EQ(m.lidar_packet_bytes(), 32 + 16 * (12 + 2 * 16) + 32);
  EXPECT_DOUBLE_EQ(m.beam_to_lidar(0, 3), 15.806);
}

TEST(OusterMetadata, BadFilesAreRejectedNamingTheKey) {
  auto message = [](const char* text) {
    try {
      parse_metadata(text);
    } catch (const MetadataError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message("not json").find("not JSON"), std::string::npos);
  EXPECT_NE(message("[1,2]").find("not a JSON object"), std::string::npos);
  EXPECT_NE(message("{}").find("beam_altitude_angles"), std::string::npos);
  EXPECT_NE(message(R"({"beam_altitude_angles":[1,2],"beam_azimuth_angles":[1]})").find("beam_azimuth_angles"), std::string::npos);
  EXPECT_NE(message(R"({"beam_altitude_angles":[1],"beam_azimuth_angles":[1],"lidar_mode":"fast"})").find("lidar_mode"), std::string::npos);
  EXPECT_NE(message(R"({"beam_altitude_angles":[1],"beam_azimuth_angles":[1],"data_format":{"udp_profile_lidar":"RNG99"}})")
                .find("udp_profile_lidar"), std::string::npos);
  EXPECT_NE(message(R"({"beam_altitude_angles":[1],"beam_azimuth_angles":[1],"data_format":{"pixels_per_column":64}})")
                .find("pixels_per_column"), std::string::npos);
}

TEST(OusterLut, MatchesTheVendorSdkXyzToAMillimetre) {
  for (const auto& c : captures()) {
    const std::string path = test::shared_data(kDir + c.json);
    TG_REQUIRE_SHARED_DATA(path);
    const Metadata m = load_metadata(path);
    const XyzLut lut(m);
    for (const auto& px : c.pixels) {
      const Eigen::Vector3f p = lut.point_m(px.column, px.beam, px.range_mm);
      EXPECT_NEAR(p.x(), px.x, 1e-3) << c.json << " beam " << px.beam << " column " << px.column;
      EXPECT_NEAR(p.y(), px.y, 1e-3) << c.json << " beam " << px.beam << " column " << px.column;
      EXPECT_NEAR(p.z(), px.z, 1e-3) << c.json << " beam " << px.beam << " column " << px.column;
    }
  }
}

bool has_point_near(const LidarFrame& f, double x, double y, double z) {
  return std::any_of(f.points.begin(), f.points.end(), [&](const LidarPoint& p) {
    return std::abs(p.x_m - x) < 1e-3 && std::abs(p.y_m - y) < 1e-3 && std::abs(p.z_m - z) < 1e-3;
  });
}

TEST(OusterAssembler, RealCapturesGiveTheVendorSdkFramesAndPoints) {
  for (const auto& c : captures()) {
    const std::string pcap_path = test::shared_data(kDir + c.pcap);
    TG_REQUIRE_SHARED_DATA(pcap_path);
    FrameAssembler assembler(load_metadata(test::shared_data(kDir + c.json)));
    std::vector<SensorFrame> frames;
    for (const auto& p : lidar_packets(pcap_path)) assembler.add(p, frames);
    assembler.flush(frames);
    ASSERT_EQ(static_cast<int>(frames.size()), c.frames) << c.pcap;
    for (size_t i = 0; i < frames.size(); ++i) {
      EXPECT_TRUE(frames[i].complete()) << c.pcap;
      EXPECT_EQ(frames[i].columns_received, 1024) << c.pcap;
      EXPECT_EQ(static_cast<int>(frames[i].frame.points.size()), c.points[i]) << c.pcap << " frame " << i;
    }
    for (const auto& px : c.pixels) EXPECT_TRUE(has_point_near(frames[0].frame, px.x, px.y, px.z)) << c.pcap << " beam " << px.beam;
    const auto& k = assembler.counters();
    EXPECT_EQ(k.malformed, 0) << c.pcap;
    EXPECT_EQ(k.lost, 0) << c.pcap;
    EXPECT_EQ(k.reordered, 0) << c.pcap;
    EXPECT_EQ(k.mismatched, 0) << c.pcap;
    EXPECT_EQ(k.frames, c.frames) << c.pcap;
  }
}

TEST(OusterAssembler, FrameTimesAreTheColumnTimestampsOfTheCapture) {
  const std::string pcap_path = test::shared_data(kDir + "OS-1-128_v2.3.0_1024x10_lb_n3.pcap");
  TG_REQUIRE_SHARED_DATA(pcap_path);
  FrameAssembler assembler(load_metadata(test::shared_data(kDir + "OS-1-128_v2.3.0_1024x10.json")));
  std::vector<SensorFrame> frames;
  for (const auto& p : lidar_packets(pcap_path)) assembler.add(p, frames);
  ASSERT_EQ(frames.size(), 3U);  // complete frames are released without waiting for the next one
  const int64_t first_ts[3] = {991587364520, 991687315250, 991787323080};
  const int64_t last_ts[3] = {991687215910, 991787226800, 991887302080};
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(frames[static_cast<size_t>(i)].frame_id, 1795 + i);
    EXPECT_EQ(frames[static_cast<size_t>(i)].frame.start_ns, first_ts[i]);
    EXPECT_EQ(frames[static_cast<size_t>(i)].frame.duration_ns, 100'000'000);
    int32_t max_offset = 0;
    for (const auto& p : frames[static_cast<size_t>(i)].frame.points) max_offset = std::max(max_offset, p.time_offset_ns);
    // The last column with a return is within the frame's last packet.
    EXPECT_LE(max_offset, last_ts[i] - first_ts[i]);
    EXPECT_GT(max_offset, last_ts[i] - first_ts[i] - 2'000'000);
  }
}

class OusterBadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string pcap_path = test::shared_data(kDir + "OS-1-128_v2.3.0_1024x10_lb_n3.pcap");
    TG_REQUIRE_SHARED_DATA(pcap_path);
    packets = lidar_packets(pcap_path);
    meta = load_metadata(test::shared_data(kDir + "OS-1-128_v2.3.0_1024x10.json"));
  }
  std::vector<std::vector<uint8_t>> packets;
  Metadata meta;
};

TEST_F(OusterBadInput, LostPacketIsCountedAndTheFrameStillDelivered) {
  FrameAssembler a(meta);
  std::vector<SensorFrame> frames;
  for (size_t i = 0; i < packets.size(); ++i)
    if (i != 70) a.add(packets[i], frames);  // packet 6 of the second frame
  a.flush(frames);
  ASSERT_EQ(frames.size(), 3U);
  EXPECT_EQ(frames[1].columns_received, 1024 - 16);
  EXPECT_FALSE(frames[1].complete());
  EXPECT_EQ(a.counters().lost, 1);
  EXPECT_TRUE(frames[0].complete());
  EXPECT_TRUE(frames[2].complete());
}

TEST_F(OusterBadInput, ReorderedPacketsAreCountedAndPlaced) {
  std::swap(packets[10], packets[11]);
  FrameAssembler a(meta);
  std::vector<SensorFrame> frames;
  for (const auto& p : packets) a.add(p, frames);
  ASSERT_EQ(frames.size(), 3U);
  EXPECT_EQ(frames[0].frame.points.size(), 107647U);
  EXPECT_EQ(a.counters().reordered, 1);
  EXPECT_EQ(a.counters().lost, 0);
}

TEST_F(OusterBadInput, LatePacketOfAReleasedFrameIsDropped) {
  std::vector<std::vector<uint8_t>> order(packets.begin(), packets.end());
  std::swap(order[63], order[64]);  // last packet of frame 1 after the first packet of frame 2
  FrameAssembler a(meta);
  std::vector<SensorFrame> frames;
  for (const auto& p : order) a.add(p, frames);
  a.flush(frames);
  ASSERT_EQ(frames.size(), 3U);
  EXPECT_EQ(frames[0].columns_received, 1008);
  EXPECT_EQ(a.counters().reordered, 1);
}

TEST_F(OusterBadInput, TruncatedOversizedAndGarbagePacketsAreMalformed) {
  FrameAssembler a(meta);
  std::vector<SensorFrame> frames;
  std::vector<uint8_t> cut(packets[0].begin(), packets[0].begin() + 100);
  std::vector<uint8_t> big = packets[0];
  big.resize(big.size() + 10);
  std::vector<uint8_t> garbage(packets[0].size(), 0xA5);
  a.add(cut, frames);
  a.add(big, frames);
  a.add(garbage, frames);  // right size, packet type 0xa5a5
  a.add({}, frames);
  EXPECT_EQ(a.counters().malformed, 4);
  EXPECT_TRUE(frames.empty());
  EXPECT_NE(a.counters().last_problem.find("8448"), std::string::npos);
  for (const auto& p : packets) a.add(p, frames);
  EXPECT_EQ(frames.size(), 3U);  // and it goes on decoding what it can
}

TEST_F(OusterBadInput, MetadataOfAnotherSensorIsReportedNotCrashed) {
  const Metadata other = load_metadata(test::shared_data(kDir + "OS-2-128-U1_v2.3.0_1024x10.json"));
  FrameAssembler a(other);
  std::vector<SensorFrame> frames;
  for (const auto& p : packets) a.add(p, frames);
  a.flush(frames);
  EXPECT_TRUE(frames.empty());
  EXPECT_EQ(a.counters().malformed, static_cast<int64_t>(packets.size()));
  EXPECT_NE(a.counters().last_problem.find("24832"), std::string::npos) << a.counters().last_problem;

  // Same layout, other initialisation (the OS-0 file has the same profile and size): decoded, flagged.
  const Metadata os0 = load_metadata(test::shared_data(kDir + "OS-0-128-U1_v2.3.0_1024x10.json"));
  FrameAssembler b(os0);
  for (const auto& p : packets) b.add(p, frames);
  EXPECT_EQ(frames.size(), 3U);
  EXPECT_EQ(b.counters().mismatched, static_cast<int64_t>(packets.size()));
  EXPECT_NE(b.counters().last_problem.find("7109750"), std::string::npos);
}

TEST_F(OusterBadInput, SensorRestartIsCounted) {
  FrameAssembler a(meta);
  std::vector<SensorFrame> frames;
  for (size_t i = 0; i < 64; ++i) a.add(packets[i], frames);
  // The same packets with another initialisation id: the sensor came back up.
  for (size_t i = 64; i < 128; ++i) {
    auto p = packets[i];
    p[4] ^= 0x01;
    a.add(p, frames);
  }
  EXPECT_EQ(a.counters().restarts, 1);
  EXPECT_EQ(frames.size(), 2U);
}

}  // namespace
}  // namespace tg::lidar::ouster
