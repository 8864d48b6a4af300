// The tunnel world against analytic truth: the alignment's coordinate maps, rays on a curve, every
// primitive's surface, volumes, niches and cross-section changes.
#include <gtest/gtest.h>

#include <cmath>

#include "firmware/sim/alignment.hpp"
#include "firmware/sim/obstacle_builders.hpp"
#include "firmware/sim/tunnel_world.hpp"

namespace tg::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Distance of a cross-section point from the lining contour (the polygon's boundary), metres.
double distance_to_contour(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& p) {
  double best = INFINITY;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Eigen::Vector2d e = poly[i] - poly[j];
    const double t = std::clamp((p - poly[j]).dot(e) / e.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (poly[j] + t * e - p).norm());
  }
  return best;
}

TEST(Alignment, TrackAndLocalCoordinatesRoundTripOnBothCurves) {
  for (double kappa : {1.0 / 5000, -1.0 / 7000}) {
    const Alignment a(kappa);
    for (const Eigen::Vector3d& t : {Eigen::Vector3d(130.0, 2.0, 6.0), Eigen::Vector3d(60.0, -8.0, 1.0), Eigen::Vector3d(100.0, 0, 0)}) {
      const Eigen::Vector3d l = a.local_from_track(100.0, t);
      EXPECT_LT((a.track_from_local(100.0, l) - t).norm(), 1e-9);
      // The lateral offset is what separates local y from track y.
      EXPECT_NEAR(a.lateral_offset_m(l), l.y() - t.y(), 1e-9);
    }
    // 30 m along a left curve of 5000 m the centre line has moved left by 30^2 / 2R = 9 cm.
    const Eigen::Vector3d p = a.local_from_track(0.0, {30.0, 0, 0});
    EXPECT_NEAR(p.y(), 30.0 * 30.0 * kappa / 2, 1e-4);
    EXPECT_NEAR(a.local_from_track_frame(0.0, 30.0).translation().y(), p.y(), 1e-12);
  }
}

TEST(TunnelWorld, RaysOnACurveHitTheLiningWhereTheCurvedTunnelIs) {
  WorldConfig c;
  c.alignment = Alignment(1.0 / 5000);
  const TunnelWorld w(c);
  const auto& poly = w.section_polygon();
  const auto region = w.region(1000.0, 900.0, 1100.0);
  // Rays from a head 4.5 m up, fanned forward and sideways: every hit, in track coordinates, lies on
  // the cross-section contour (a straight extrusion would miss it by up to 40 cm at 90 m).
  int hits = 0;
  for (int i = 0; i < 200; ++i) {
    const double az = (i % 20 - 10) * 0.08, el = (i / 20) * 0.04 - 0.1;
    const Eigen::Vector3d d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    const auto hit = region->cast({{0.0, 0.5, 4.5}, d}, 90.0);
    if (!hit) continue;
    ++hits;
    const Eigen::Vector3d track = w.alignment().track_from_local(1000.0, Eigen::Vector3d(0.0, 0.5, 4.5) + hit->range_m * d);
    EXPECT_LT(distance_to_contour(poly, {track.y(), track.z()}), 2e-4) << "ray " << i << " at range " << hit->range_m;
  }
  EXPECT_GT(hits, 150);
}

TEST(TunnelWorld, CastInTheMapFrameAgreesWithARegionFarDownACurve) {
  WorldConfig c;
  c.alignment = Alignment(-1.0 / 6000);
  const TunnelWorld w(c);
  const Eigen::Isometry3d map_from_track = w.alignment().local_from_track_frame(0.0, 4000.0);
  const Eigen::Vector3d o = map_from_track * Eigen::Vector3d(0, 0.2, 4.0);
  const Eigen::Vector3d d = map_from_track.linear() * Eigen::Vector3d(0.9, 0.1, 0.42).normalized();
  const auto a = w.cast({o, d}, 80);
  const auto b = w.region(4000.0, 3900.0, 4100.0)->cast({{0, 0.2, 4.0}, Eigen::Vector3d(0.9, 0.1, 0.42).normalized()}, 80);
  ASSERT_TRUE(a && b);
  EXPECT_NEAR(a->range_m, b->range_m, 1e-6);
}

TEST(Primitives, RayHitsLieOnTheSurfaceOfEveryShape) {
  const CrossSection section = default_double_track_section();
  std::vector<Obstacle> obstacles{
      make_raised_object(section, {10.0, 67.0, 0.02, 0.03, 0.10, false}),
      make_raised_object(section, {12.0, 70.0, 0.0, 0.012, 0.08, true}),
      make_cable(section, {20.0, 30.0, 60.0, 64.0, 0.03, 0.0, 1.0, 0.02}),
      make_cantilever(section, {40.0}),
      make_anchor_section(section, {50.0}),
      make_transition(section, {90.0, 2.0, 6.0, 0.05, 40.0, 100.0}),
  };
  for (size_t i = 0; i < obstacles.size(); ++i) obstacles[i].id = static_cast<int32_t>(i + 1);
  const TunnelWorld w(section, obstacles);
  const auto region = w.region(0.0, -50.0, 200.0);
  int checked = 0;
  for (const auto& o : obstacles) {
    o.for_each_part([&](const Primitive& p) {
      // Aim at sample points of the surface from a point inside the tunnel.
      const auto samples = surface_samples(p, 0.05);
      for (size_t k = 0; k < samples.size(); k += std::max<size_t>(1, samples.size() / 7)) {
        const Eigen::Vector3d target = samples[k];
        const Eigen::Vector3d origin(target.x() - 2.0, 0.0, 4.0);
        const auto hit = region->cast({origin, (target - origin).normalized()}, 50);
        ASSERT_TRUE(hit);
        if (hit->obstacle_id != o.id) continue;  // another part of it is in the way
        const Eigen::Vector3d at = origin + hit->range_m * (target - origin).normalized();
        double sdf = INFINITY;
        o.for_each_part([&](const Primitive& q) { sdf = std::min(sdf, std::abs(signed_distance(q, at))); });
        EXPECT_LT(sdf, 2e-3) << o.kind << " part shape " << static_cast<int>(p.shape) << " at " << at.transpose();
        ++checked;
      }
    });
  }
  EXPECT_GT(checked, 40);
}

TEST(Primitives, VolumesAgreeWithTheirSamplesAndTheFormulas) {
  const CrossSection section = default_double_track_section();
  const Obstacle band = make_transition(section, {0.0, 2.0, 6.0, 0.05, 40.0, 100.0});
  double analytic = 0;
  band.for_each_part([&](const Primitive& p) { analytic += volume_m3(p); });
  // A band 50 mm deep over 60 deg of a 6.4 m arch, 6 m at full depth and two 2 m ramps at half.
  const double expected = (60.0 * kPi / 180.0) / 2 * (6.4 * 6.4 - 6.35 * 6.35) * (6.0 + 2.0);
  EXPECT_NEAR(analytic, expected, 0.002 * expected);
  Primitive cyl;
  cyl.shape = ObstacleShape::kCylinder;
  cyl.p0 = {0, 0, 0};
  cyl.p1 = {0, 0, 0.1};
  cyl.radius_m = 0.005;
  EXPECT_NEAR(volume_m3(cyl), kPi * 0.005 * 0.005 * 0.1, 1e-12);
  for (const auto& q : volume_samples(cyl, 1000)) EXPECT_LT(signed_distance(cyl, q), 0.0);
}

TEST(TunnelWorld, ANicheSendsRaysIntoTheWallAndItsBackIsWhereItShouldBe) {
  const CrossSection section = default_double_track_section();
  NicheSpec spec;
  spec.chainage_m = 20.0;
  spec.depth_m = 1.0;
  const Obstacle niche = make_niche(section, spec);
  const TunnelWorld w(section, {niche});
  const auto region = w.region(0.0, -50.0, 100.0);
  // A horizontal ray to the left at 1.3 m height: without the niche it meets the wall at y ~ 3.8 m.
  const auto plain = region->cast({{10.0, 0.0, 1.3}, {0, 1, 0}}, 30);
  const auto into = region->cast({{20.0, 0.0, 1.3}, {0, 1, 0}}, 30);
  ASSERT_TRUE(plain && into);
  EXPECT_EQ(plain->obstacle_id, 0);
  EXPECT_GT(into->range_m, plain->range_m + 0.9);
  EXPECT_NEAR(into->range_m, niche.centre.y() + niche.half_extent_m.y(), 1e-9);
}

TEST(TunnelWorld, ACrossSectionChangeStandsInFromTheArchByItsDepth) {
  const CrossSection section = default_double_track_section();
  const Obstacle band = make_transition(section, {30.0, 2.0, 6.0, 0.05, 40.0, 100.0});
  const TunnelWorld w(section, {band});
  const auto region = w.region(0.0, -50.0, 100.0);
  const Eigen::Vector2d c = section.arcs.front().centre;
  auto radius_hit = [&](double s, double angle_deg) {
    const Eigen::Vector3d o(s, c.x(), c.y());
    const Eigen::Vector3d d(0, std::cos(angle_deg * kPi / 180), std::sin(angle_deg * kPi / 180));
    return region->cast({o, d}, 20)->range_m;
  };
  EXPECT_NEAR(radius_hit(20.0, 70.0), 6.4, 1e-9);          // before it
  EXPECT_NEAR(radius_hit(33.0, 70.0), 6.35, 1e-9);         // at full depth
  EXPECT_NEAR(radius_hit(31.0, 70.0), 6.4 - 0.025, 1e-6);  // half way up the ramp
  EXPECT_NEAR(radius_hit(33.0, 110.0), 6.4, 1e-9);         // beside it
}

TEST(LiningModel, RoughnessHasTheRmsAskedForAndJointsAreGrooves) {
  LiningModel l;
  l.roughness_m = 0.002;
  double sum2 = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double v = l.offset_m({i * 0.0731, 3.0 + std::sin(i * 0.37), 5.0 + std::cos(i * 0.11)});
    sum2 += v * v;
  }
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.002, 0.0004);
  LiningModel j;
  j.joint_spacing_m = 12;
  EXPECT_NEAR(j.offset_m({24.0, 1, 7}), j.joint_depth_m, 1e-12);
  EXPECT_EQ(j.offset_m({30.0, 1, 7}), 0.0);
}

}  // namespace
}  // namespace tg::sim
