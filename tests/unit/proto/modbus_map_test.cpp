#include "proto/modbus_map.hpp"

#include <gtest/gtest.h>

#include <set>

#include "tests/support/child_process.hpp"
#include "tests/support/test_env.hpp"

namespace tg::modbus_map {
namespace {

HostCommand sample_command() {
  HostCommand c;
  c.heartbeat = 65535;
  c.sequence = 1234;
  c.state = SystemState::kRun;
  c.failsafe = false;
  c.failsafe_reasons = 0;
  c.leading_direction = -1;
  c.overall_risk = 2;
  c.retraction_mm = {0, 100, 250, 1000};
  auto& u = c.urgent[1];
  u.valid = true;
  u.obstacle_class = 2;
  u.risk = 2;
  u.actuator = 2;
  u.distance_ahead_mm = 70000;  // above 65535: needs both words
  u.clearance_mm = -23;
  u.lateral_mm = -1200;
  u.vertical_mm = 7800;
  u.size_mm = {3000, 25, 25};
  u.track_id = 0x00012345;
  u.chainage_mm = -123456789;
  return c;
}

TEST(ModbusMap, HostCommandRoundTrips) {
  const HostCommand c = sample_command();
  const HostWords w = encode(c);
  HostCommand d;
  ASSERT_FALSE(decode(w, d).has_value());
  EXPECT_EQ(c, d);
}

TEST(ModbusMap, ArmReportRoundTrips) {
  ArmReport r;
  r.heartbeat = 7;
  r.acknowledged_sequence = 99;
  r.controller_state = 1;
  r.retraction_mm = {-5, 0, 120, 1000};
  r.target_mm = {0, 0, 200, 1000};
  const ArmWords w = encode(r);
  ArmReport d;
  ASSERT_FALSE(decode(w, d).has_value());
  EXPECT_EQ(r, d);
}

TEST(ModbusMap, ThirtyTwoBitValuesAreHighWordFirst) {
  const HostWords w = encode(sample_command());
  const uint16_t base = kObstacleBlock[1];
  EXPECT_EQ(w[base + kObDistanceAhead], 0x0001);  // 70000 = 0x00011170
  EXPECT_EQ(w[base + kObDistanceAhead + 1], 0x1170);
  EXPECT_EQ(w[base + kObTrackId], 0x0001);
  EXPECT_EQ(w[base + kObTrackId + 1], 0x2345);
}

TEST(ModbusMap, OutOfRangeValueIsNamedInTheError) {
  HostWords w = encode(sample_command());
  w[kCommandedRetraction + 2] = 1001;
  HostCommand d;
  const auto err = decode(w, d);
  ASSERT_TRUE(err.has_value());
  EXPECT_EQ(err->address, kCommandedRetraction + 2);
  EXPECT_NE(err->message.find("commanded_retraction_antenna_2"), std::string::npos) << err->message;
  EXPECT_NE(err->message.find("1001"), std::string::npos) << err->message;
}

TEST(ModbusMap, FailsafeRetractsEverything) {
  const HostCommand c = failsafe_command(kReasonHeadSilent);
  EXPECT_TRUE(c.failsafe);
  EXPECT_EQ(c.state, SystemState::kFailsafe);
  EXPECT_EQ(c.failsafe_reasons, kReasonHeadSilent);
  for (auto r : c.retraction_mm) EXPECT_EQ(r, kMaxRetractionMm);
}

TEST(ModbusMap, TableCoversBlocksWithoutOverlap) {
  std::set<uint16_t> covered;
  for (const auto& r : registers()) {
    for (int i = 0; i < words(r.type); ++i) {
      EXPECT_TRUE(covered.insert(static_cast<uint16_t>(r.address + i)).second) << "overlap at " << r.address + i;
    }
  }
  // The host block and the arm block are contiguous, so that each is one request.
  for (uint16_t a = kHostBlock; a < kHostBlock + kHostBlockWords; ++a) EXPECT_TRUE(covered.count(a)) << a;
  for (uint16_t a = kArmBlock; a < kArmBlock + kArmBlockWords; ++a) EXPECT_TRUE(covered.count(a)) << a;
  EXPECT_EQ(covered.count(kHostBlock + kHostBlockWords), 0u);
  EXPECT_EQ(find(kInfoMapVersion)->min, kMapVersion);
  EXPECT_EQ(covering(kObstacleBlock[0] + kObDistanceAhead + 1)->address, kObstacleBlock[0] + kObDistanceAhead);
  EXPECT_EQ(covering(99), nullptr);
}

TEST(ModbusMap, DocumentedTableMatchesTheHeader) {
  const std::string doc = test::read_file(test::source("proto/modbus_register_map.md"));
  ASSERT_FALSE(doc.empty()) << "proto/modbus_register_map.md is missing";
  EXPECT_NE(doc.find(markdown_table()), std::string::npos)
      << "proto/modbus_register_map.md is out of date: regenerate it with tg-modbus-map --markdown";
}

}  // namespace
}  // namespace tg::modbus_map
