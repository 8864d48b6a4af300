// The swept envelope: exact geometric cases (plain and inflated contour, poses, curvature, direction).
#include "host/envelope/sweep.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "common/config.hpp"
#include "tests/unit/risk/synthetic_tunnel.hpp"

namespace tg::envelope {
namespace {

// An antenna 1 m wide and 0.2 m deep at z 7.0 .. 7.2 (outer face up), on an arm that retracts down.
EnvelopeConfig square_antenna() {
  EnvelopeConfig c;
  c.actuators.push_back({"arm", {{0.9, 4.5}, {1.1, 4.5}, {1.1, 6.0}, {0.9, 6.0}}, {0, -1}});
  c.actuators.push_back({"antenna_1", {{-0.5, 7.0}, {0.5, 7.0}, {0.5, 7.2}, {-0.5, 7.2}}, {0, -1}});
  c.margin_m = 0.03;
  c.monitor_band_m = 0.08;
  c.zone_near_m = 3;
  c.zone_far_m = 20;
  c.arm_front_x_m = 0.75;
  c.arm_rear_x_m = -0.75;
  return c;
}

densify::DensePoint at(double x, double y, double z) {
  densify::DensePoint p{};
  p.xyz_m = Eigen::Vector3f(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
  return p;
}

TEST(EnvelopeSweep, PointJustInsideAndJustOutsideTheInflatedContour) {
  SweptEnvelope e(square_antenna());
  // 29 mm above the outer face: outside the plain envelope, inside the inflated one (margin 30 mm).
  const auto inside = e.classify({10, 0, 7.229}, 0);
  EXPECT_EQ(inside.actuator, 1);
  EXPECT_NEAR(inside.clearance_m, 0.029, 1e-9);
  EXPECT_LT(inside.clearance_m - e.margin_m(), 0.0);
  // 31 mm: outside both.
  const auto outside = e.classify({10, 0, 7.231}, 0);
  EXPECT_NEAR(outside.clearance_m - e.margin_m(), 0.001, 1e-9);
  // Beyond a corner the inflated envelope is round (Minkowski sum with a disc): 30 mm from the corner
  // along the diagonal is exactly on it.
  const double d = 0.03 / std::sqrt(2.0);
  EXPECT_NEAR(e.classify({10, 0.5 + d, 7.2 + d}, 0).clearance_m - e.margin_m(), 0.0, 1e-9);
  // Inside the contour: negative, the depth to the nearest face.
  EXPECT_NEAR(e.classify({10, 0, 7.15}, 0).clearance_m, -0.05, 1e-9);
}

TEST(EnvelopeSweep, ReportedPoseMovesOnlyTheNowClearance) {
  SweptEnvelope e(square_antenna());
  e.set_reported_retraction_mm({0, 100, 0, 0});
  const auto c = e.classify({10, 0, 7.25}, 0);
  EXPECT_NEAR(c.clearance_m, 0.05, 1e-9);       // working position: what avoidance is computed from
  EXPECT_NEAR(c.clearance_now_m, 0.15, 1e-9);   // the antenna is 100 mm further down now
  e.set_reported_retraction_mm({200, 100, 0, 0});  // the arm carries the antenna
  EXPECT_NEAR(e.classify({10, 0, 7.25}, 0).clearance_now_m, 0.35, 1e-9);
}

TEST(EnvelopeSweep, TrackCoordinatesFollowTheCurve) {
  const double kappa = 1.0 / 300.0;  // 300 m radius, curving left
  for (double s : {3.0, 10.0, 20.0}) {
    for (double y : {-1.0, 0.0, 2.0}) {
      const Eigen::Vector3d t(s, y, 7.1);
      const Eigen::Vector3d v = vehicle_from_track(t, kappa);
      EXPECT_NEAR((track_from_vehicle(v, kappa) - t).norm(), 0.0, 1e-9);
    }
  }
  // Railway radii (5000 m and more, either way), where the series of the arc is used: the same as the
  // arc's own formula, and the same round trip.
  for (double k : {1.0 / 5000, -1.0 / 5000, 1.0 / 7000, -1.0 / 20000}) {
    for (double s : {-25.0, -3.0, 0.5, 10.0, 25.0}) {
      for (double y : {-3.0, 0.0, 2.5}) {
        const Eigen::Vector3d t(s, y, 7.1);
        const Eigen::Vector3d v = vehicle_from_track(t, k);
        const Eigen::Vector3d back = track_from_vehicle(v, k);
        EXPECT_NEAR((back - t).norm(), 0.0, 1e-9) << k << " " << s << " " << y;
        const double r = 1.0 / k, rho = std::copysign(std::hypot(v.x(), v.y() - r), r);
        const Eigen::Vector3d exact(std::atan2(v.x() / rho, (r - v.y()) / rho) * r, r - rho, v.z());
        EXPECT_NEAR((back - exact).norm(), 0.0, 1e-9) << k << " " << s << " " << y;
      }
    }
  }
  // The centre line 20 m along a 300 m curve is 0.667 m to the left of the vehicle's x axis.
  const Eigen::Vector3d v = vehicle_from_track({20, 0, 0}, kappa);
  EXPECT_NEAR(v.y(), 300.0 * (1 - std::cos(20.0 / 300.0)), 1e-9);
  EXPECT_NEAR(v.y(), 0.6662, 1e-3);
}

TEST(EnvelopeSweep, SweepFollowsTheCurvatureAndTheDirection) {
  SweptEnvelope e(square_antenna());
  const double kappa = 1.0 / 300.0;
  // A point 20 mm above the antenna's left end where the track will be 15 m on: in vehicle
  // coordinates it lies 0.37 m further left, beyond the antenna, where a straight sweep misses it.
  const Eigen::Vector3d p = vehicle_from_track({15.75, 0.45, 7.22}, kappa);
  const Eigen::Vector3d behind = vehicle_from_track({-15.75, 0.45, 7.22}, kappa);
  EXPECT_GT(p.y(), 0.8);
  std::vector<densify::DensePoint> map{at(p.x(), p.y(), p.z()), at(behind.x(), behind.y(), behind.z()), at(2.0, 0, 7.22)};
  std::vector<ZonePoint> zone;
  auto n = e.sweep(map, {1, kappa}, 0.1, 0.1, zone);
  ASSERT_EQ(zone.size(), 1u);
  EXPECT_EQ(zone[0].index, 0u);
  EXPECT_EQ(zone[0].direction, 1);
  EXPECT_NEAR(zone[0].ahead_m, 15.0, 1e-5);
  EXPECT_NEAR(zone[0].clearance_m, 0.02, 1e-5);
  EXPECT_EQ(n.watched, 1);
  // Straight sweep: the point is 0.37 m off the antenna.
  zone.clear();
  e.sweep(map, {1, 0.0}, 0.1, 0.1, zone);
  EXPECT_TRUE(zone.empty());
  // Travelling the other way: the point behind leads; at standstill both.
  zone.clear();
  e.sweep(map, {-1, kappa}, 0.1, 0.1, zone);
  ASSERT_EQ(zone.size(), 1u);
  EXPECT_EQ(zone[0].index, 1u);
  EXPECT_EQ(zone[0].direction, -1);
  EXPECT_NEAR(zone[0].ahead_m, 15.0, 1e-5);
  zone.clear();
  e.sweep(map, {0, kappa}, 0.1, 0.1, zone);
  EXPECT_EQ(zone.size(), 2u);
}

TEST(EnvelopeSweep, ZoneLimitsAreAheadOfTheLeadingFace) {
  SweptEnvelope e(square_antenna());
  std::vector<densify::DensePoint> map{at(0.75 + 2.99, 0, 7.21), at(0.75 + 3.01, 0, 7.21), at(0.75 + 19.99, 0, 7.21),
                                       at(0.75 + 20.01, 0, 7.21)};
  std::vector<ZonePoint> zone;
  e.sweep(map, {1, 0}, 0.1, 0.1, zone);
  ASSERT_EQ(zone.size(), 2u);
  EXPECT_EQ(zone[0].index, 1u);
  EXPECT_EQ(zone[1].index, 2u);
}

TEST(EnvelopeSweep, NonFinitePointsAreCountedNotUsed) {
  SweptEnvelope e(square_antenna());
  std::vector<densify::DensePoint> map{at(10, 0, 7.21), at(NAN, 0, 7.21), at(10, INFINITY, 7.21)};
  std::vector<ZonePoint> zone;
  const auto n = e.sweep(map, {1, 0}, 0.1, 0.1, zone);
  EXPECT_EQ(n.non_finite, 2);
  EXPECT_EQ(zone.size(), 1u);
}

// The sweep against the per-point definition on a random map: blocks and groups of four that end part
// way (2503 points), NaN and infinite coordinates in every lane position, a curve, both directions. A
// point is in the zone exactly when its track position lies ahead of a leading face and its exact
// distance to the contours is within the watch distance.
TEST(EnvelopeSweep, RandomMapGivesEveryPointOfTheZoneAndNoOther) {
  SweptEnvelope e(square_antenna());
  const double kappa = 1.0 / 5000.0, watch = 0.1;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> s(-24, 24), y(-0.8, 1.4), z(4.3, 7.5);
  std::vector<densify::DensePoint> map;
  int bad = 0;
  for (int i = 0; i < 2503; ++i) {
    const Eigen::Vector3d v = vehicle_from_track({s(rng), y(rng), z(rng)}, kappa);
    map.push_back(at(v.x(), v.y(), v.z()));
    if (i % 97 == 5 || i % 89 == 2) {
      map.back().xyz_m[i % 3] = i % 2 ? NAN : -INFINITY;
      ++bad;
    }
  }
  for (int direction : {1, -1, 0}) {
    std::vector<ZonePoint> zone, zone3;
    // exact_below_m beyond watch + the grid's error: every watched point gets its exact distance.
    const auto n = e.sweep(map, {direction, kappa}, watch, watch + 0.02, zone);
    e.sweep(map, {direction, kappa}, watch, watch + 0.02, zone3, nullptr, 3);
    EXPECT_EQ(n.non_finite, bad);
    size_t k = 0, expected = 0;
    for (size_t i = 0; i < map.size(); ++i) {
      if (!map[i].xyz_m.allFinite()) continue;
      const auto c = e.classify(map[i].xyz_m.cast<double>(), kappa);
      const bool front = direction >= 0 && c.s_m >= 0.75 + 3 && c.s_m <= 0.75 + 20;
      const bool rear = direction <= 0 && c.s_m <= -0.75 - 3 && c.s_m >= -0.75 - 20;
      if (!(front || rear) || c.clearance_m > watch) continue;
      ++expected;
      ASSERT_LT(k, zone.size()) << "point " << i << " missing";
      EXPECT_EQ(zone[k].index, i) << "direction " << direction;
      EXPECT_EQ(zone[k].direction, front ? 1 : -1);
      EXPECT_NEAR(zone[k].clearance_m, c.clearance_m, 1e-6);
      EXPECT_NEAR(zone[k].ahead_m, front ? c.s_m - 0.75 : -0.75 - c.s_m, 1e-5);
      while (k < zone.size() && zone[k].index <= i) ++k;
    }
    EXPECT_EQ(zone.size(), expected) << "direction " << direction;
    EXPECT_GT(expected, 100u);
    ASSERT_EQ(zone3.size(), zone.size());
    for (size_t i = 0; i < zone.size(); ++i) EXPECT_EQ(zone3[i].index, zone[i].index);
  }
}

// Contours may overlap (an antenna drawn over the end of the arm): a point inside both is as deep as
// it is in the one it is deepest in, whichever contour is tried first, as the arm's own clearance says.
TEST(EnvelopeSweep, APointInsideTwoOverlappingContoursIsAsDeepAsInTheDeeperOne) {
  EnvelopeConfig c = square_antenna();
  c.actuators[0].contour_m = {{-0.4, 6.0}, {0.4, 6.0}, {0.4, 7.15}, {-0.4, 7.15}};  // the arm's end inside the antenna
  SweptEnvelope e(c);
  const Eigen::Vector2d p(0.0, 7.12);  // 30 mm inside the arm's end, 80 mm inside the antenna
  const auto working = e.working().clearance(p);
  EXPECT_NEAR(working.plain_m, -0.08, 1e-9);
  EXPECT_EQ(working.actuator, 1);
  for (int hint : {-1, 0, 1}) {
    const auto x = e.exact(p, hint);
    EXPECT_NEAR(x.distance_m, -0.08, 1e-9) << "hint " << hint;
    EXPECT_EQ(x.contour, 1) << "hint " << hint;
  }
  // The sweep (grid, then exact near the contours) gives the same.
  std::vector<densify::DensePoint> map{at(10, p.x(), p.y())};
  std::vector<ZonePoint> zone;
  e.sweep(map, {1, 0}, 0.1, 0.1, zone);
  ASSERT_EQ(zone.size(), 1u);
  EXPECT_NEAR(zone[0].clearance_m, -0.08, 1e-6);
  EXPECT_EQ(zone[0].contour, 1);
}

// A monitor strip (the lining between antennas, never acted on) drawn over an antenna's corner: a
// point inside both counts against the antenna, however much deeper it lies in the strip.
TEST(EnvelopeSweep, APointInsideAnAntennaAndAMonitorStripCountsAgainstTheAntenna) {
  EnvelopeConfig c = square_antenna();
  c.monitor.push_back({"strip", {{0.3, 6.9}, {1.5, 6.9}, {1.5, 7.5}, {0.3, 7.5}}});
  SweptEnvelope e(c);
  const Eigen::Vector2d p(0.45, 7.1);  // 50 mm inside the antenna's end, 150 mm inside the strip
  for (int hint : {-1, 0, 1, 2}) {
    const auto x = e.exact(p, hint);
    EXPECT_NEAR(x.distance_m, -0.05, 1e-9) << "hint " << hint;
    EXPECT_EQ(x.contour, 1) << "hint " << hint;
  }
  // Outside every actuator, inside the strip: the strip.
  const auto in_strip = e.exact({1.0, 7.2}, 1);
  EXPECT_EQ(in_strip.contour, 2);
  EXPECT_LT(in_strip.distance_m, 0);
}

TEST(EnvelopeSweep, ArmStateOutOfRangeIsNamed) {
  EXPECT_FALSE(retraction_problem({0, 100, 0, 0}, 4, 1000));
  const auto p = retraction_problem({0, 1200, 0, 0}, 4, 1000);
  ASSERT_TRUE(p);
  EXPECT_NE(p->find("actuator 1"), std::string::npos) << *p;
  EXPECT_NE(p->find("1200"), std::string::npos) << *p;
  EXPECT_TRUE(retraction_problem({-300, 0, 0, 0}, 4, 1000));
  EXPECT_FALSE(retraction_problem({0, 0, 0, 5000}, 3, 1000));  // only configured actuators count
}

TEST(EnvelopeSweep, ConfigRejectsANegativeMarginAndANonSimpleContour) {
  auto negative = config::Node::parse(R"(
margin_m: -0.01
actuators:
  - {name: arm, retract_direction: [0, -1], contour_m: [0, 0, 1, 0, 1, 1]}
)");
  try {
    parse_envelope_config(negative);
    FAIL() << "a negative margin was accepted";
  } catch (const config::Error& e) {
    EXPECT_NE(e.key().find("margin_m"), std::string::npos) << e.what();
  }
  auto bowtie = config::Node::parse(R"(
actuators:
  - {name: arm, retract_direction: [0, -1], contour_m: [0, 0, 1, 1, 1, 0, 0, 1]}
)");
  try {
    parse_envelope_config(bowtie);
    FAIL() << "a self-crossing contour was accepted";
  } catch (const config::Error& e) {
    EXPECT_NE(e.key().find("contour_m"), std::string::npos) << e.what();
    EXPECT_NE(e.expected().find("simple polygon"), std::string::npos) << e.what();
  }
}

TEST(ContourFrame, CoordinateAlongTheContourIsContinuousAroundCorners) {
  const Polygon square = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  ContourFrame f(square, 0.1);
  // Perimeter 4 plus four quarter arcs of radius 0.1.
  EXPECT_NEAR(f.perimeter_m(), 4 + 2 * 3.14159265358979 * 0.1, 1e-9);
  // Walking around the square 0.1 outside, u grows steadily, including through the corner fans.
  double last = -1;
  int wraps = 0;
  for (int k = 0; k <= 400; ++k) {
    const double a = 2 * 3.14159265358979 * k / 400;
    const Eigen::Vector2d p = Eigen::Vector2d(0.5, 0.5) + 0.75 * Eigen::Vector2d(std::cos(a), std::sin(a));
    const auto c = f.at(p);
    EXPECT_GT(c.signed_distance_m, 0);
    if (c.u_m < last - 1) {
      ++wraps;
    } else if (last >= 0) {
      EXPECT_LT(std::abs(c.u_m - last), 0.1);
    }
    last = c.u_m;
  }
  EXPECT_EQ(wraps, 1);
  // A point standing out of the face shares its u with the face point below it.
  EXPECT_NEAR(f.at({0.3, 1.05}).u_m, f.at({0.3, 1.2}).u_m, 1e-12);
}

TEST(ContourFrame, TheEdgesMeetingACoordinateAreItsEdgeOrTheTwoBesideItsCorner) {
  const Polygon square = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  ContourFrame f(square, 0.1);
  const Eigen::Vector2d down(0, -1), right(1, 0), up(0, 1), left(-1, 0);
  // Points beside an edge and beside a corner (nearest the vertex: its arc); u wraps.
  const std::vector<std::pair<Eigen::Vector2d, std::array<Eigen::Vector2d, 2>>> cases{
      {{0.5, -0.2}, {down, down}}, {{1.2, 0.3}, {right, right}}, {{0.3, 1.05}, {up, up}}, {{-0.1, 0.9}, {left, left}},
      {{1.1, 1.1}, {right, up}},   {{1.2, -0.05}, {down, right}}, {{-0.1, -0.3}, {left, down}}};
  for (const auto& [p, expected] : cases) {
    const double u = f.at(p).u_m;
    for (const double wrapped : {u, u + f.perimeter_m(), u - f.perimeter_m()}) {
      const auto normals = f.edge_normals_at(wrapped);
      EXPECT_NEAR((normals[0] - expected[0]).norm(), 0.0, 1e-12) << p.transpose() << " u " << wrapped;
      EXPECT_NEAR((normals[1] - expected[1]).norm(), 0.0, 1e-12) << p.transpose() << " u " << wrapped;
    }
  }
}

}  // namespace
}  // namespace tg::envelope
