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

// The summary counts causes, not their ticking figures.
TEST(FailsafeMonitor, CausesAreTheTextsPartsWithoutTheirFigures) {
  using V = std::vector<std::string>;
  EXPECT_EQ(failsafe_causes("head F1 silent for 301 ms"), V{"head F1 silent"});
  EXPECT_EQ(failsafe_causes("head F1 silent for 412 ms"), failsafe_causes("head F1 silent for 301 ms"));
  EXPECT_EQ(failsafe_causes("waiting for head R1 (120 ms since start); waiting for odometry"), (V{"waiting for head R1", "waiting for odometry"}));
  EXPECT_EQ(failsafe_causes("no view ahead of end B: 0 dense-map points near the envelope ahead of it while moving "
                            "(at least 2000 expected, safety.min_view_points): are heads with end B configured?"),
            V{"no view ahead of end B"});
  EXPECT_EQ(failsafe_causes("arm state not read for 600 ms; dense map with 3 NaN points"), (V{"arm state not read", "dense map with 3 NaN points"}));
  EXPECT_EQ(failsafe_causes(""), V{});

  // And the monitor's own texts: a silent head's duration goes, the head stays.
  SafetyConfig c;
  c.odometry_required = false;
  c.arm_required = false;
  FailsafeMonitor m(c, {"F1", "R1"}, 0);
  m.heard_head("F1", 0);
  EXPECT_EQ(failsafe_causes(m.evaluate(400 * kMs).text), (V{"head F1 silent", "waiting for head R1"}));
  EXPECT_EQ(failsafe_causes(m.evaluate(900 * kMs).text), failsafe_causes(m.evaluate(400 * kMs).text));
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
