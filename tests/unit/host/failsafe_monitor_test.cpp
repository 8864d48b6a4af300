#include "host/safety/failsafe_monitor.hpp"

#include <gtest/gtest.h>

#include "proto/modbus_map.hpp"

namespace tg::safety {
namespace {

constexpr int64_t kMs = 1'000'000;

TEST(FailsafeMonitor, StartupUntilEveryInputIsHeard) {
  FailsafeMonitor m(SafetyConfig{}, {"F1", "F2"}, 0);
  auto v = m.evaluate(10 * kMs);
  EXPECT_TRUE(v.reasons & modbus_map::kReasonStartup);
  EXPECT_NE(v.text.find("F1"), std::string::npos);
  m.heard_head("F1", 20 * kMs);
  m.heard_head("F2", 20 * kMs);
  m.heard_odometry(20 * kMs);
  m.heard_arm(20 * kMs, 20 * kMs);
  EXPECT_FALSE(m.evaluate(30 * kMs).failsafe()) << m.evaluate(30 * kMs).text;
}

TEST(FailsafeMonitor, SilentHeadAfterItsTimeout) {
  SafetyConfig c;
  c.odometry_required = false;
  c.arm_required = false;
  FailsafeMonitor m(c, {"F1"}, 0);
  m.heard_head("F1", 0);
  EXPECT_FALSE(m.evaluate(300 * kMs).failsafe());
  const auto v = m.evaluate(301 * kMs);
  EXPECT_EQ(v.reasons, modbus_map::kReasonHeadSilent);
  EXPECT_EQ(v.text, "head F1 silent for 301 ms");
}

TEST(FailsafeMonitor, FrozenArmHeartbeatAndStaleOdometry) {
  FailsafeMonitor m(SafetyConfig{}, {"F1"}, 0);
  m.heard_head("F1", 1000 * kMs);
  m.heard_odometry(600 * kMs);
  m.heard_arm(1000 * kMs, 400 * kMs);  // read now, but its heartbeat last changed 600 ms ago
  const auto v = m.evaluate(1000 * kMs);
  EXPECT_EQ(v.reasons, modbus_map::kReasonInputStale);
  EXPECT_NE(v.text.find("odometry silent for 400 ms"), std::string::npos) << v.text;
  EXPECT_NE(v.text.find("arm heartbeat frozen for 600 ms"), std::string::npos) << v.text;
}

}  // namespace
}  // namespace tg::safety
