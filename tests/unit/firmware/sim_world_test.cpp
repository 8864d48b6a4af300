#include <gtest/gtest.h>

#include <cmath>

#include "common/config.hpp"
#include "firmware/sim/scenario.hpp"
#include "firmware/sim/sim_lidar.hpp"
#include "firmware/sim/tunnel_world.hpp"

namespace tg::sim {
namespace {

TEST(TunnelWorld, VerticalRayFromTrackCentreHitsTheCrownOfTheArch) {
  TunnelWorld w(default_double_track_section(), {});
  const auto hit = w.cast({{10, 0, 4.5}, {0, 0, 1}}, 50);
  ASSERT_TRUE(hit);
  // Arch centre (-2.5, 2.0), radius 6.4: above y = 0 the lining is at z = 2 + sqrt(6.4^2 - 2.5^2).
  EXPECT_NEAR(4.5 + hit->range_m, 2.0 + std::sqrt(6.4 * 6.4 - 2.5 * 2.5), 1e-9);
  EXPECT_EQ(hit->obstacle_id, 0);
}

TEST(TunnelWorld, BoxOnTheLiningIsHitBeforeTheLining) {
  Obstacle box;
  box.id = 5;
  box.kind = "raised_object";
  box.centre = {20, 0, 7.8};
  box.half_extent_m = {0.05, 0.05, 0.1};
  TunnelWorld w(default_double_track_section(), {box});
  const auto hit = w.cast({{20, 0, 4.5}, {0, 0, 1}}, 50);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->obstacle_id, 5);
  EXPECT_NEAR(4.5 + hit->range_m, 7.7, 1e-9);
  // A ray 1 m further along misses the box.
  EXPECT_EQ(w.cast({{21, 0, 4.5}, {0, 0, 1}}, 50)->obstacle_id, 0);
}

TEST(TunnelWorld, CableCylinderIsHitOnItsSurface) {
  Obstacle cable;
  cable.id = 2;
  cable.shape = ObstacleShape::kCylinder;
  cable.p0 = {0, 1.0, 5.0};
  cable.p1 = {10, 1.0, 5.0};
  cable.radius_m = 0.01;
  TunnelWorld w(default_double_track_section(), {cable});
  const auto hit = w.cast({{5, 1.0, 4.0}, {0, 0, 1}}, 50);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->obstacle_id, 2);
  EXPECT_NEAR(hit->range_m, 0.99, 1e-9);
}

TEST(SimLidar, FrameHasTheConfiguredRateAndOrderedTimes) {
  TunnelWorld w(default_double_track_section(), {});
  SimLidarConfig cfg;
  cfg.range_sigma_m = 0;
  ConstantSpeedMotion motion;
  motion.epoch_ns = 0;
  Eigen::Isometry3d mount = Eigen::Isometry3d::Identity();
  mount.translation() = Eigen::Vector3d(1, 0, 4.5);
  mount.linear() = Eigen::AngleAxisd(-20 * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
  SimLidar lidar(w, cfg, mount, motion);
  const auto f = lidar.frame(3);
  EXPECT_EQ(f.start_ns, 300'000'000);
  // Inside a closed tube every beam returns: 240 000 points/s at 10 Hz.
  EXPECT_EQ(f.points.size(), 24000u);
  for (size_t i = 1; i < f.points.size(); ++i) ASSERT_GE(f.points[i].time_offset_ns, f.points[i - 1].time_offset_ns);
  EXPECT_LT(f.points.back().time_offset_ns, f.duration_ns);
}

TEST(Scenario, UnknownObstacleTypeNamesEntryAndField) {
  auto n = config::Node::parse(
      "tunnel: {}\nmotion: {}\nobstacles:\n  - {type: raised_object, size_m: [0.1, 0.1, 0.1], centre_m: [1, 0, 7]}\n"
      "  - {type: spaceship, size_m: [1, 1, 1], centre_m: [2, 0, 7]}\n");
  try {
    parse_scenario(n);
    FAIL();
  } catch (const config::Error& e) {
    EXPECT_EQ(e.key(), "obstacles[1].type");
    EXPECT_EQ(e.value(), "spaceship");
  }
}

TEST(Scenario, NegativeSizeIsRejected) {
  auto n = config::Node::parse(
      "tunnel: {}\nmotion: {}\nobstacles:\n  - {type: cable, size_m: [0.1, -0.1, 0.1], centre_m: [1, 0, 7]}\n");
  try {
    parse_scenario(n);
    FAIL();
  } catch (const config::Error& e) {
    EXPECT_EQ(e.key(), "obstacles[0].size_m");
  }
}

TEST(Scenario, OnLiningPlacementProtrudesInwardFromTheArch) {
  auto n = config::Node::parse(
      "tunnel: {}\nmotion: {speed_kmh: 36}\nobstacles:\n"
      "  - {type: raised_object, size_m: [0.1, 0.1, 0.2], on_lining: {chainage_m: 30, angle_deg: 90}}\n");
  const Scenario s = parse_scenario(n);
  ASSERT_EQ(s.obstacles.size(), 1u);
  EXPECT_NEAR(s.motion.speed_m_s, 10.0, 1e-12);
  const auto& o = s.obstacles[0];
  // At 90 degrees the arch is straight above its centre (y = -2.5): the box spans 8.2 .. 8.4 m.
  EXPECT_NEAR(o.centre.y(), -2.5, 1e-9);
  EXPECT_NEAR(o.centre.z(), 2.0 + 6.4 - 0.1, 1e-9);
  TunnelWorld w(s.section, s.obstacles);
  const auto hit = w.cast({{30, -2.5, 4.0}, {0, 0, 1}}, 50);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->obstacle_id, 1);
  EXPECT_NEAR(4.0 + hit->range_m, 8.2, 1e-9);
}

}  // namespace
}  // namespace tg::sim
