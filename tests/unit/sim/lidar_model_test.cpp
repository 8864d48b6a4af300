// The LiDAR model: what a beam's footprint does to thin objects, range noise as specified, the scan
// pattern, determinism, and exact ground-truth poses on a curve.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "firmware/sim/obstacle_builders.hpp"
#include "firmware/sim/sim_lidar.hpp"

namespace tg::sim {
namespace {

// A LiDAR at the arch centre looking straight up at the crown, its vertical (wide, 0.28 deg) beam
// axis across the track, with a narrow field of view so that many beams land near the target.
struct UpLooker {
  TunnelWorld world;
  SimLidarConfig config;
  ConstantSpeedMotion motion;
  Eigen::Isometry3d mount = Eigen::Isometry3d::Identity();
  UpLooker(std::vector<Obstacle> obstacles, SimLidarConfig c) : world(default_double_track_section(), std::move(obstacles)), config(c) {
    motion.speed_m_s = 0.0;
    mount.translation() = Eigen::Vector3d(0.0, -2.5, 2.0);
    mount.linear().col(0) = Eigen::Vector3d::UnitZ();  // sensor x: up
    mount.linear().col(1) = Eigen::Vector3d::UnitX();  // sensor y (azimuth): along the track
    mount.linear().col(2) = Eigen::Vector3d::UnitY();  // sensor z (elevation): across the track
  }
  // Points as (height above the sensor, distance from the track-parallel axis through it).
  std::vector<Eigen::Vector2d> points(int frames) {
    SimLidar lidar(world, config, mount, motion);
    std::vector<Eigen::Vector2d> r;
    for (int n = 0; n < frames; ++n)
      for (const auto& p : lidar.frame(n).points) r.emplace_back(p.x_m, std::hypot(p.x_m, p.z_m));
    return r;
  }
};

SimLidarConfig quiet_narrow() {
  SimLidarConfig c;
  c.fov_horizontal_deg = 3.0;
  c.fov_vertical_deg = 3.0;
  c.range_sigma_m = 0.0;
  c.angular_sigma_deg = 0.0;
  c.false_alarm_ratio = 0.0;
  return c;
}

// A 5 mm cable 60 mm proud of the crown, along the track right above the sensor.
Obstacle thin_cable() {
  Obstacle o;
  o.id = 7;
  o.kind = "cable";
  o.shape = ObstacleShape::kCylinder;
  const double z = 2.0 + 6.4 - 0.06 + 0.0025;
  o.p0 = {-5.0, -2.5, z};
  o.p1 = {5.0, -2.5, z};
  o.radius_m = 0.0025;
  return o;
}

TEST(SimLidarFootprint, AFiveMillimetreCableNeverShowsItsTrueHeight) {
  const double lining = 6.4, cable_face = 6.4 - 0.06;
  UpLooker rig({thin_cable()}, quiet_narrow());
  int near_lining = 0, mixed = 0, at_cable = 0;
  for (const auto& p : rig.points(5)) {
    const double r = p.y();  // the lining and the cable are round about this axis
    if (r > lining - 0.003) ++near_lining;
    else if (r < cable_face + 0.005) ++at_cable;
    else ++mixed;
  }
  // Its 5 mm fill a fifth of the 31 mm wide footprint at best: the point lands between the cable
  // and the lining, never on the cable.
  EXPECT_EQ(at_cable, 0);
  EXPECT_GT(mixed, 100);
  EXPECT_GT(near_lining, 5 * mixed);  // only beams within half a footprint (18 mm) of the cable mix

  // The same beams idealised to lines (no divergence) see the cable where it is.
  SimLidarConfig line = quiet_narrow();
  line.divergence_horizontal_deg = line.divergence_vertical_deg = 0.0;
  UpLooker ideal({thin_cable()}, line);
  int ideal_at_cable = 0;
  for (const auto& p : ideal.points(5)) ideal_at_cable += p.y() < cable_face + 0.001;
  EXPECT_GT(ideal_at_cable, 5);
}

TEST(SimLidarFootprint, AWideBracketReturnsItsFaceAndOnlyItsEdgesMix) {
  const CrossSection section = default_double_track_section();
  Obstacle bracket = make_raised_object(section, {0.0, 90.0, 0.3, 0.1, 0.06, false});
  bracket.id = 3;
  UpLooker rig({bracket}, quiet_narrow());
  int face = 0, mixed = 0;
  for (const auto& p : rig.points(3)) {
    if (std::abs(p.x() - 6.34) < 1e-3) ++face;     // the flat face, 60 mm below the crown
    else if (p.y() < 6.4 - 0.002) ++mixed;         // between face and lining
  }
  EXPECT_GT(face, 500);
  EXPECT_GT(mixed, 0);
  EXPECT_LT(mixed, face);  // only beams within half a footprint (15 mm) of its long edges
}

TEST(SimLidarNoise, RangeNoiseIsTwoCentimetresOnABrightTargetAtTwentyMetres) {
  Obstacle wall;
  wall.id = 9;
  wall.kind = "catenary_frame";
  wall.centre = {20.05, 0.0, 2.5};
  wall.half_extent_m = {0.05, 2.0, 2.0};
  wall.reflectivity = 120;  // 80 % diffuse on the Livox scale
  SimLidarConfig c;
  c.fov_horizontal_deg = 2.0;
  c.fov_vertical_deg = 2.0;
  c.false_alarm_ratio = 0.0;
  ConstantSpeedMotion still;
  still.speed_m_s = 0.0;
  Eigen::Isometry3d mount = Eigen::Isometry3d::Identity();
  mount.translation() = Eigen::Vector3d(0.0, 0.0, 2.5);
  const TunnelWorld world(default_double_track_section(), {wall});
  SimLidar lidar(world, c, mount, still);
  double sum = 0, sum2 = 0;
  int n = 0;
  for (const auto& p : lidar.frame(0).points) {
    const double err = p.x_m - 20.0;  // the wall's face, along the optical axis
    sum += err;
    sum2 += err * err;
    ++n;
  }
  ASSERT_GT(n, 20000);
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(sd, 0.02, 0.002);
  EXPECT_NEAR(mean, 0.0, 0.001);
}

TEST(ScanPattern, IsNonRepetitiveAndCoversMoreWithIntegrationTime) {
  const ScanPattern p(81.7, 25.1, 3);
  EXPECT_GT((p.direction(5) - p.direction(5 + 24000)).norm(), 1e-4);
  std::vector<Beam> fast;
  p.fill(1'000'000'007ull, 3, fast);
  for (int i = 0; i < 3; ++i) EXPECT_LT((fast[static_cast<size_t>(i)].direction - p.direction(1'000'000'007ull + static_cast<uint64_t>(i))).norm(), 1e-9);
  std::set<std::pair<int, int>> cells;
  size_t after_frame = 0;
  for (uint64_t k = 0; k < 120000; ++k) {
    const Beam b = p.beam(k);
    EXPECT_LE(std::abs(b.azimuth_rad), 81.7 / 2 * M_PI / 180 + 1e-12);
    cells.insert({static_cast<int>(std::floor(b.azimuth_rad * 180 / M_PI / 0.2)), static_cast<int>(std::floor(b.elevation_rad * 180 / M_PI / 0.2))});
    if (k + 1 == 24000) after_frame = cells.size();
  }
  const size_t total = static_cast<size_t>(std::ceil(81.7 / 0.2) * std::ceil(25.1 / 0.2));
  EXPECT_LT(after_frame, cells.size());
  EXPECT_LT(static_cast<double>(after_frame), 0.8 * static_cast<double>(total));
  EXPECT_GT(static_cast<double>(cells.size()), 0.99 * static_cast<double>(total));
}

TEST(SimLidar, FramesAreDeterministicWhateverTheOrder) {
  const TunnelWorld w(default_double_track_section(), {thin_cable()});
  ConstantSpeedMotion m;
  const Eigen::Isometry3d mount(Eigen::Translation3d(1.0, 0.0, 4.5));
  SimLidar a(w, SimLidarConfig{}, mount, m), b(w, SimLidarConfig{}, mount, m);
  a.frame(1);
  const auto fa = a.frame(4);
  const auto fb = b.frame(4);
  ASSERT_EQ(fa.points.size(), fb.points.size());
  for (size_t i = 0; i < fa.points.size(); i += 97) EXPECT_EQ(fa.points[i].x_m, fb.points[i].x_m);
}

TEST(SimLidar, PointsPosedByTheTruePoseLieOnTheCurvedLining) {
  WorldConfig c;
  c.alignment = Alignment(1.0 / 5000);
  const TunnelWorld w(c);
  ConstantSpeedMotion m;
  m.start_chainage_m = 300;
  m.speed_m_s = 20.0;  // fast, so that motion within the frame matters
  SimLidarConfig lc;
  lc.range_sigma_m = lc.angular_sigma_deg = lc.false_alarm_ratio = 0.0;
  const Eigen::Isometry3d mount(Eigen::Translation3d(1.0, 0.6, 4.5));
  SimLidar lidar(w, lc, mount, m);
  const auto f = lidar.frame(2);
  const auto& poly = w.section_polygon();
  double worst = 0;
  for (size_t i = 0; i < f.points.size(); i += 11) {
    const auto& p = f.points[i];
    const Eigen::Vector3d map = map_from_vehicle(w, m, f.start_ns + p.time_offset_ns) * mount * Eigen::Vector3d(p.x_m, p.y_m, p.z_m);
    const Eigen::Vector3d track = w.alignment().track_from_local(0.0, map);
    double d = INFINITY;
    for (size_t a = 0, b = poly.size() - 1; a < poly.size(); b = a++) {
      const Eigen::Vector2d e = poly[a] - poly[b], q(track.y(), track.z());
      const double t = std::clamp((q - poly[b]).dot(e) / e.squaredNorm(), 0.0, 1.0);
      d = std::min(d, (poly[b] + t * e - q).norm());
    }
    worst = std::max(worst, d);
  }
  // Float points (1 um at 10 m) and the polygon's chords (0.1 mm on the arch).
  EXPECT_LT(worst, 5e-4);
}

}  // namespace
}  // namespace tg::sim
