#include "firmware/head/head_config.hpp"

#include <gtest/gtest.h>

#include "common/config.hpp"
#include "tests/support/test_env.hpp"

namespace tg::head {
namespace {

TEST(HeadConfig, DemoConfigsAreValid) {
  for (const char* f : {"head-F1.yaml", "head-F2.yaml", "head-R1.yaml"}) {
    const auto c = load_head_config(test::source(std::string("deploy/config/demo/") + f));
    EXPECT_EQ(c.lidar.driver, "sim");
    EXPECT_TRUE(test::exists(c.scenario_path)) << c.scenario_path;
  }
}

TEST(HeadConfig, BadHeadIdIsNamed) {
  auto n = config::Node::parse("head_id: f-1\nlidar: {driver: sim, mount: {xyz_m: [0,0,0], rpy_deg: [0,0,0]}}\n");
  try {
    parse_head_config(n);
    FAIL();
  } catch (const config::Error& e) {
    EXPECT_EQ(e.key(), "head_id");
    EXPECT_EQ(e.value(), "f-1");
  }
}

TEST(HeadConfig, SimDriverNeedsAScenario) {
  auto n = config::Node::parse("head_id: F1\nlidar: {driver: sim, mount: {xyz_m: [0,0,0], rpy_deg: [0,0,0]}}\n");
  try {
    parse_head_config(n);
    FAIL();
  } catch (const config::Error& e) {
    EXPECT_EQ(e.key(), "scenario");
  }
}

TEST(HeadConfig, UnknownDriverAndKeyAreRejected) {
  auto a = config::Node::parse("head_id: F1\nscenario: s.yaml\nlidar: {driver: velodyne, mount: {xyz_m: [0,0,0], rpy_deg: [0,0,0]}}\n");
  EXPECT_THROW(parse_head_config(a), config::Error);
  auto b = config::Node::parse("head_id: F1\nscenario: s.yaml\nlidar: {driver: sim, mount: {xyz_m: [0,0,0], rpy_deg: [0,0,0]}}\nlidr: {}\n");
  try {
    parse_head_config(b);
    FAIL();
  } catch (const config::Error& e) {
    EXPECT_EQ(e.key(), "lidr");
  }
}

}  // namespace
}  // namespace tg::head
