#include "host/app/host_config.hpp"

#include <gtest/gtest.h>

#include "common/config.hpp"
#include "tests/support/test_env.hpp"

namespace tg::host {
namespace {

// The error a config is rejected with (a failure when it is accepted), as tests/unit/sim/scenario_test.cpp does.
config::Error parse_error(const std::string& yaml) {
  try {
    auto n = config::Node::parse(yaml);
    parse_host_config(n);
  } catch (const config::Error& e) {
    return e;
  }
  ADD_FAILURE() << "accepted:\n" << yaml;
  return config::Error("", "", "");
}

TEST(HostConfig, DemoConfigIsValid) {
  const auto c = load_host_config(test::source("deploy/config/demo/host.yaml"));
  EXPECT_EQ(c.heads.size(), 3u);
  EXPECT_EQ(c.pipeline.envelope.actuators.size(), 4u);
  EXPECT_DOUBLE_EQ(c.pipeline.envelope.margin_m, 0.03);
  EXPECT_EQ(c.pipeline.head_end.at("R1"), -1);
}

const char* kMinimal =
    "heads: [{id: F1, end: A}]\n"
    "envelope:\n"
    "  actuators:\n"
    "    - {name: arm, retract_direction: [0, -1], contour_m: [0, 0, 1, 0, 1, 1]}\n";

TEST(HostConfig, MinimalConfigGetsTheDocumentedDefaults) {
  auto n = config::Node::parse(kMinimal);
  const auto c = parse_host_config(n);
  EXPECT_EQ(c.safety.head_silent_ms, 300);
  EXPECT_EQ(c.modbus.response_timeout_ms, 100);
  EXPECT_DOUBLE_EQ(c.pipeline.envelope.zone_near_m, 3.0);
  EXPECT_DOUBLE_EQ(c.pipeline.envelope.zone_far_m, 20.0);
}

TEST(HostConfig, NegativeMarginIsRejected) {
  const auto e = parse_error(std::string(kMinimal) + "  margin_m: -0.01\n");
  EXPECT_EQ(e.key(), "envelope.margin_m");
  EXPECT_EQ(e.value(), "-0.01");
}

TEST(HostConfig, ClearanceHoldLongerThanTheTrackWindowIsRejected) {
  auto ok = config::Node::parse(std::string(kMinimal) + "tracking: {clearance_hold_s: 0}\n");
  EXPECT_DOUBLE_EQ(parse_host_config(ok).pipeline.tracking.clearance_hold_s, 0.0);
  const auto e = parse_error(std::string(kMinimal) + "tracking: {window_s: 1, clearance_hold_s: 2}\n");
  EXPECT_EQ(e.key(), "tracking.clearance_hold_s");
  EXPECT_NE(e.expected().find("window_s"), std::string::npos) << e.what();
}

TEST(HostConfig, SelfIntersectingContourIsRejected) {
  const auto e = parse_error(
      "heads: [{id: F1, end: A}]\nenvelope:\n  actuators:\n"
      "    - {name: arm, retract_direction: [0, -1], contour_m: [0, 0, 1, 1, 1, 0, 0, 1]}\n");
  EXPECT_EQ(e.key(), "envelope.actuators[0].contour_m");
  EXPECT_NE(e.expected().find("simple polygon"), std::string::npos) << e.what();
}

TEST(HostConfig, DuplicateHeadAndBadEndAreRejected) {
  const std::string envelope = std::string(kMinimal).substr(std::string(kMinimal).find("envelope:"));
  EXPECT_EQ(parse_error("heads: [{id: F1, end: A}, {id: F1, end: B}]\n" + envelope).key(), "heads[1].id");
  EXPECT_EQ(parse_error("heads: [{id: F1, end: C}]\n" + envelope).key(), "heads[0].end");
}

}  // namespace
}  // namespace tg::host
