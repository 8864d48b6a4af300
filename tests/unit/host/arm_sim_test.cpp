#include <tg/arm_state.hpp>

#include <gtest/gtest.h>

#include "host/tools/arm_sim/arm_model.hpp"
#include "host/tools/arm_sim/register_access.hpp"

namespace tg::armsim {
namespace {

constexpr int64_t kMs = 1'000'000;

modbus_map::HostCommand run_command(uint16_t heartbeat, uint16_t antenna2_mm) {
  modbus_map::HostCommand c;
  c.heartbeat = heartbeat;
  c.state = modbus_map::SystemState::kRun;
  c.failsafe = false;
  c.failsafe_reasons = 0;
  c.retraction_mm = {0, 0, antenna2_mm, 0};
  return c;
}

TEST(ArmModel, MovesAtTheConfiguredRate) {
  ArmModelConfig cfg;
  cfg.rate_mm_s = 100;
  ArmModel m(cfg);
  m.step(1);
  for (int t = 0; t <= 20; ++t) {  // 1 s of commands at 50 Hz, heartbeat alive
    m.command(run_command(static_cast<uint16_t>(t), 0), t * 50 * kMs);
    m.step(t * 50 * kMs + 1);
  }
  // Started stowed at 1000 mm, moved 100 mm/s for 1 s towards 0.
  EXPECT_NEAR(m.report().retraction_mm[0], 900, 6);
  EXPECT_EQ(m.report().controller_state, +tg::arm_state::CONTROLLER_MOVING);
}

TEST(ArmModel, RetractsOnItsOwnWhenTheHostHeartbeatStops) {
  ArmModelConfig cfg;
  cfg.rate_mm_s = 10000;
  cfg.watchdog_ns = 500 * kMs;
  ArmModel m(cfg);
  m.step(1);
  m.command(run_command(1, 50), 0);
  m.step(100 * kMs);
  EXPECT_EQ(m.report().retraction_mm[2], 50);
  m.command(run_command(1, 50), 400 * kMs);  // same heartbeat: not alive
  m.step(501 * kMs);
  EXPECT_TRUE(m.watchdog_tripped());
  m.step(600 * kMs);
  EXPECT_EQ(m.report().controller_state, +tg::arm_state::CONTROLLER_SAFE);
  EXPECT_EQ(m.report().retraction_mm[2], 1000);
  EXPECT_EQ(m.watchdog_trips(), 1);
}

TEST(RegisterAccess, EveryErrorPathOfTheMap) {
  using namespace modbus_map;
  EXPECT_EQ(check_request(kFnReadHolding, 0, kHostBlockWords, {}), 0);
  EXPECT_EQ(check_request(kFnReadHolding, kArmBlock, kArmBlockWords, {}), 0);
  EXPECT_EQ(check_request(kFnReadHolding, 60, 1, {}), kExIllegalDataAddress);                  // gap
  EXPECT_EQ(check_request(kFnReadHolding, kArmBlock, kArmBlockWords + 1, {}), kExIllegalDataAddress);
  EXPECT_EQ(check_request(kFnReadHolding, 5000, 1, {}), kExIllegalDataAddress);
  EXPECT_EQ(check_request(0x01, 0, 1, {}), kExIllegalFunction);                                  // coils
  const uint16_t one[] = {1};
  EXPECT_EQ(check_request(kFnWriteSingle, kArmHeartbeat, 1, one), kExIllegalDataAddress);       // arm's register
  EXPECT_EQ(check_request(kFnWriteSingle, kInfoMapVersion, 1, one), kExIllegalDataAddress);     // read-only
  const uint16_t too_far[] = {1001};
  EXPECT_EQ(check_request(kFnWriteSingle, kCommandedRetraction, 1, too_far), kExIllegalDataValue);
  const uint16_t ok[] = {250};
  EXPECT_EQ(check_request(kFnWriteSingle, kCommandedRetraction, 1, ok), 0);
  // Half of a 32-bit value cannot be written.
  EXPECT_EQ(check_request(kFnWriteSingle, kObstacleBlock[0] + kObDistanceAhead + 1, 1, one), kExIllegalDataAddress);
  const auto words = encode(failsafe_command(kReasonStartup));
  EXPECT_EQ(check_request(kFnWriteMultiple, 0, kHostBlockWords, words), 0);
}

}  // namespace
}  // namespace tg::armsim
