// Features: PCA box of a rotated box, the volume of a cylinder (and the box's 27 % over-estimate).
#include "host/features/obb.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>

#include <tg/obstacle.hpp>

#include "host/features/describe.hpp"
#include "host/pipeline/detect.hpp"
#include "tests/unit/risk/synthetic_tunnel.hpp"

namespace tg::features {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(OrientedBox, RotatedBoxGivesItsAxesAndEdges) {
  const Eigen::Vector3d size(0.40, 0.15, 0.06);
  const Eigen::Matrix3d rot = (Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(-0.4, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(0.25, Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
  const Eigen::Vector3d centre(12.0, -0.4, 7.6);
  std::vector<Eigen::Vector3d> pts;
  for (const auto& p : risk_test::sample_box_surface(size, 6000, 0.0, 5)) pts.push_back(rot * p + centre);
  // PCA alone: its axes are a fraction of a degree off the box's, which a 0.4 m edge turns into
  // millimetres on the others.
  const OrientedBox pca = pca_box(pts);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(pca.extent_m[k], size[k], 0.005) << k;
  // Refined (what the pipeline reports): edges within 1 mm.
  const OrientedBox b = fit_box(pts, box_support(pts));
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(b.extent_m[k], size[k], 0.001) << k;
  EXPECT_NEAR((b.centre_m - centre).norm(), 0.0, 0.005);
  // Axes: the box's own, up to sign (within 1 degree).
  for (int k = 0; k < 3; ++k) EXPECT_GT(std::abs(b.axes.col(k).dot(rot.col(k))), std::cos(kPi / 180)) << k;
  EXPECT_NEAR(b.axes.determinant(), 1.0, 1e-9);
  EXPECT_NEAR(b.volume_m3(), size.prod(), 0.03 * size.prod());
  // The quaternion maps the box's x axis to its largest edge.
  EXPECT_NEAR((b.rotation() * Eigen::Vector3d::UnitX() - b.axes.col(0)).norm(), 0, 1e-9);
}

// The hull's vertices decide every min/max box: along any direction, the extreme of the support is
// the extreme of all the points; and the box fitted over them is the box fitted over all points.
TEST(OrientedBox, TheHullsVerticesGiveTheSameBoxAsEveryPoint) {
  struct Case {
    const char* name;
    std::vector<Eigen::Vector3d> pts;
  };
  std::vector<Case> cases;
  cases.push_back({"box", risk_test::sample_box_surface({0.30, 0.12, 0.10}, 4000, 0.0005, 3)});
  cases.push_back({"bar", risk_test::sample_bar_surface({10, 0, 7}, Eigen::Vector3d(1, 0.3, 0.1), 0.6, 0.02, 3000, 0.0003, 9)});
  cases.push_back({"lining patch", {}});  // 2 x 0.5 m of lining with 2 mm noise: thin, nearly flat
  for (int i = 0; i < 2000; ++i) {
    const double u = std::fmod(i * 0.618034, 1.0), v = std::fmod(i * 0.414214, 1.0);
    cases.back().pts.emplace_back(10 + 2 * u, 0.5 * v, 7 + 0.002 * std::sin(i * 12.9898));
  }
  cases.push_back({"flat", {}});  // exactly planar: no 3D hull, every point is kept
  for (int i = 0; i < 400; ++i) cases.back().pts.emplace_back(std::fmod(i * 0.618034, 1.0), std::fmod(i * 0.414214, 1.0), 0.0);
  for (const auto& c : cases) {
    const auto support = box_support(c.pts);
    ASSERT_GE(support.size(), 4u) << c.name;
    ASSERT_LE(support.size(), c.pts.size()) << c.name;
    for (int d = 0; d < 200; ++d) {
      const Eigen::Vector3d dir(std::sin(d * 1.3) * std::cos(d * 0.7), std::sin(d * 1.3) * std::sin(d * 0.7), std::cos(d * 1.3));
      double all_max = -INFINITY, support_max = -INFINITY;
      for (const auto& p : c.pts) all_max = std::max(all_max, p.dot(dir));
      for (const auto& p : support) support_max = std::max(support_max, p.dot(dir));
      EXPECT_NEAR(support_max, all_max, 1e-12) << c.name << " direction " << d;
    }
    const OrientedBox a = fit_box(c.pts, c.pts), b = fit_box(c.pts, support);
    EXPECT_NEAR((a.extent_m - b.extent_m).norm(), 0, 1e-9) << c.name;
    EXPECT_NEAR((a.centre_m - b.centre_m).norm(), 0, 1e-9) << c.name;
    EXPECT_NEAR((a.axes - b.axes).norm(), 0, 1e-9) << c.name;
  }
  // A lining patch's thousands of points come down to a few dozen.
  EXPECT_LT(box_support(cases[2].pts).size(), 200u);
  EXPECT_EQ(box_support(cases[3].pts).size(), cases[3].pts.size());
}

TEST(Volume, CylinderVolumeWithinFivePercentWhereTheBoxIsOff27Percent) {
  // A 40 mm round bar, 0.6 m long, sampled all round (0.3 mm noise).
  const double r = 0.02, len = 0.6;
  const double truth = kPi * r * r * len;
  const auto pts = risk_test::sample_bar_surface({10, 0, 7}, Eigen::Vector3d(1, 0.3, 0.1), len, r, 3000, 0.0003, 9);
  const double box = pca_box(pts).volume_m3();
  EXPECT_NEAR(box / truth, 4 / kPi, 0.05);  // the box over-estimates a cylinder by 27 %
  const VolumeEstimate v = estimate_volume(pts, box_support(pts), Eigen::Vector3d::Zero(), 0);
  EXPECT_TRUE(v.round);
  EXPECT_NEAR(v.volume_m3 / truth, 1.0, 0.05);
}

TEST(Volume, CableLyingOnTheLiningSeenFromOneSide) {
  // A 30 mm cable on the lining (normal -z: the lining is the vault above), only its lower half seen.
  const double r = 0.015, len = 1.2;
  const double truth = kPi * r * r * len;
  const Eigen::Vector3d normal(0, 0, -1);
  const auto pts = risk_test::sample_bar_surface({8, 0.2, 7.5 - r}, {1, 0, 0}, len, r, 2000, 0.0003, 4, true, normal);
  // The PCA box of the visible half is 2r x r x L = 0.64 of the cylinder ...
  EXPECT_LT(pca_box(pts).volume_m3(), 0.75 * truth);
  // ... with the lining (its top is 2r out of the lining) the estimate is within 5 %.
  const VolumeEstimate v = estimate_volume(pts, box_support(pts), normal, 2 * r);
  EXPECT_TRUE(v.round);
  EXPECT_NEAR(v.volume_m3 / truth, 1.0, 0.05);
}

TEST(Volume, BoxIsNotRound) {
  const Eigen::Vector3d size(0.30, 0.12, 0.10);
  const auto pts = risk_test::sample_box_surface(size, 4000, 0.0005, 3);
  const VolumeEstimate v = estimate_volume(pts, box_support(pts), Eigen::Vector3d::Zero(), 0);
  EXPECT_FALSE(v.round);
  EXPECT_NEAR(v.volume_m3 / size.prod(), 1.0, 0.05);
}

// The obstacle of most points that the whole chain finds in the synthetic tunnel with one box in it
// (the demo envelope, train at chainage 100 m going +x).
std::optional<Obstacle> largest_obstacle(const risk_test::Box& box) {
  risk_test::SceneConfig scene;
  scene.boxes.push_back(box);
  envelope::SweptEnvelope env(risk_test::demo_envelope());
  const auto map = risk_test::make_dense_map(scene);
  pipeline::DetectionWorkspace ws;
  const auto d = pipeline::detect_obstacles(map, env, {1, 0.0}, 100.0, pipeline::DetectionConfig{}, ws);
  if (d.obstacles.empty()) return std::nullopt;
  return *std::max_element(d.obstacles.begin(), d.obstacles.end(), [](const auto& a, const auto& b) { return a.points < b.points; });
}

// The host spreads the sweep and the features over its `threads`: the detection must not depend on
// how many. Four brackets and a bar above the antennas, 4-16 m ahead (three or more obstacles), with
// 1 and with 3 workers.
TEST(Detection, TheSameOnAnyNumberOfThreads) {
  risk_test::SceneConfig scene;
  const double lining_z = 7.891;
  for (double x0 : {4.0, 7.5, 11.0, 15.5}) scene.boxes.push_back({{x0, -0.02, lining_z - 0.12}, {x0 + 0.04, 0.02, lining_z + 0.02}});
  scene.bars.push_back({{6.0, 0.4, 7.80}, 3.0, 0.02});
  envelope::SweptEnvelope env(risk_test::demo_envelope());
  const auto map = risk_test::make_dense_map(scene);
  pipeline::DetectionConfig one, three;
  three.threads = 3;
  pipeline::DetectionWorkspace ws1, ws3;
  const auto a = pipeline::detect_obstacles(map, env, {1, 1.0 / 6000}, 100.0, one, ws1);
  const auto b = pipeline::detect_obstacles(map, env, {1, 1.0 / 6000}, 100.0, three, ws3);
  EXPECT_EQ(a.sweep.watched, b.sweep.watched);
  EXPECT_EQ(a.sweep.ahead, b.sweep.ahead);
  EXPECT_EQ(a.sweep.corridor, b.sweep.corridor);
  ASSERT_EQ(ws1.zone.size(), ws3.zone.size());
  for (size_t k = 0; k < ws1.zone.size(); ++k) {
    ASSERT_EQ(ws1.zone[k].index, ws3.zone[k].index) << k;
    ASSERT_EQ(ws1.zone[k].clearance_m, ws3.zone[k].clearance_m) << k;
  }
  ASSERT_GE(a.obstacles.size(), 3u);
  ASSERT_EQ(a.obstacles.size(), b.obstacles.size());
  for (size_t k = 0; k < a.obstacles.size(); ++k) {
    const auto &x = a.obstacles[k], &y = b.obstacles[k];
    EXPECT_EQ(x.points, y.points) << k;
    EXPECT_EQ(x.obstacle_class, y.obstacle_class) << k;
    EXPECT_EQ(x.centroid_m, y.centroid_m) << k;
    EXPECT_EQ(x.box.extent_m, y.box.extent_m) << k;
    EXPECT_EQ(x.box.axes, y.box.axes) << k;
    EXPECT_EQ(x.volume_m3, y.volume_m3) << k;
    EXPECT_EQ(x.clearance_m, y.clearance_m) << k;
    EXPECT_EQ(x.clearance_now_m, y.clearance_now_m) << k;
    EXPECT_EQ(x.profile_yz_m, y.profile_yz_m) << k;
  }
  ASSERT_EQ(a.blockers.size(), b.blockers.size());
}

TEST(Position, TallBracketIsReportedAtItsVolumesCentreNotAtItsPointsMean) {
  // A bracket 40 x 40 mm, 150 mm out of the lining above antenna 2 (lining at (0.0, 7.891)), 6 m ahead:
  // the heads below see its inward face and its front, the band watches it from 20 mm above the
  // lining: the points' mean sits centimetres inwards of its centre.
  const double lining_z = 7.891, x0 = 6.75, h = 0.150;
  const auto found = largest_obstacle({{x0, -0.02, lining_z - h}, {x0 + 0.04, 0.02, lining_z + 0.02}});
  ASSERT_TRUE(found);
  const Obstacle& o = *found;
  EXPECT_EQ(o.obstacle_class, 1);  // raised object
  // Its centre: half way out of the lining (which is tilted 23 degrees here, so the inside part's
  // centre lies a few millimetres off the box's), in the middle of its 40 mm along the track.
  const Eigen::Vector3d centre(x0 + 0.02, 0.0, lining_z - 0.5 * h);
  // Out of the lining (here mostly z) to a few millimetres (the points' mean is 45 mm inwards); along
  // the track, where a 40 mm bracket's echoes are pure, the points' mean leans to its front face.
  EXPECT_NEAR(o.centroid_m.z(), centre.z(), 0.006) << (o.centroid_m - centre).transpose();
  EXPECT_LT((o.centroid_m - centre).norm(), 0.02) << (o.centroid_m - centre).transpose();
  EXPECT_NEAR(o.chainage_m, 100 + x0 + 0.02, 0.02);
}

TEST(Position, ABlockOffAnAntennasInnerFaceIsReportedWhereItIsWithNoLiningToMoveItOff) {
  // A 40 mm block 50 mm off antenna 1's inner face (which looks away from the lining: no lining model
  // there), 6 m ahead. A compact object beside the lining is placed half its height out of the lining;
  // here there is no lining to measure its height from, so it stays at its points.
  const auto env_cfg = risk_test::demo_envelope();
  const Eigen::Vector2d a(1.086, 6.873), b(1.811, 6.245);  // the inner face (deploy/config/demo/host.yaml)
  const Eigen::Vector2d c = 0.5 * (a + b) + 0.05 * env_cfg.actuators[1].retract_direction;
  const double x0 = 6.75, half = 0.02;
  const auto found = largest_obstacle({{x0, c.x() - half, c.y() - half}, {x0 + 2 * half, c.x() + half, c.y() + half}});
  ASSERT_TRUE(found);
  EXPECT_EQ(found->actuator, 1);
  EXPECT_EQ(found->obstacle_class, 1);  // raised object
  const Eigen::Vector3d centre(x0 + half, c.x(), c.y());
  EXPECT_LT((found->centroid_m - centre).norm(), 0.025) << (found->centroid_m - centre).transpose();
}

TEST(Position, WideBracketIsReportedAtItsMiddleAlongTheTrackNotAtItsFace) {
  // A bracket 100 mm along the track, 150 mm across, 140 mm out of the lining above antenna 2, 6 m
  // ahead: its echoes are pure, from its face (most) and its top; the points' mean sits at the face's
  // side of its centre, 2-3 cm before it, and a square footprint would take it 150 mm thick (+50 % volume).
  const double lining_z = 7.891, x0 = 6.75, along = 0.10, across = 0.15, h = 0.14;
  const auto found = largest_obstacle({{x0, -0.5 * across, lining_z - h}, {x0 + along, 0.5 * across, lining_z + 0.02}});
  ASSERT_TRUE(found);
  const Obstacle& o = *found;
  EXPECT_EQ(o.obstacle_class, 1);  // raised object
  EXPECT_NEAR(o.chainage_m, 100 + x0 + 0.5 * along, 0.01);
  // Half way out of the lining, to 2 cm: the lining is tilted 23 degrees across it, so its top stands
  // 108-172 mm out of the lining, and the top is told by its highest part.
  EXPECT_NEAR(o.centroid_m.z(), lining_z - 0.5 * h, 0.02) << o.centroid_m.transpose();
  // Height x width x thickness of what is inside the tunnel (first order in the tilt: 0.1 x 0.15 x 0.14).
  EXPECT_NEAR(o.volume_m3 / (along * across * h), 1.0, 0.15) << o.volume_m3;
}

// The generated message's constants are declared, not defined: copies, for EXPECT_EQ's references.
constexpr int8_t kRaised = tg::obstacle::CLASS_RAISED_OBJECT, kCable = tg::obstacle::CLASS_CABLE,
                 kAnchor = tg::obstacle::CLASS_ANCHOR_SECTION, kFrame = tg::obstacle::CLASS_CATENARY_FRAME,
                 kLining = tg::obstacle::CLASS_CROSS_SECTION_CHANGE;

// A fragment as describe() gives it: class from its own geometry (a raised object), its span along the
// track, its place in the cross-section, its width across and its height out of the lining.
Obstacle fragment(double near_m, double length_m, double y_m, double z_m, double across_m, double height_m, int actuator = 2) {
  Obstacle o;
  o.obstacle_class = tg::obstacle::CLASS_RAISED_OBJECT;
  o.actuator = actuator;
  o.points = 4;
  o.chainage_near_m = near_m;
  o.chainage_far_m = near_m + length_m;
  o.chainage_m = near_m + 0.5 * length_m;
  o.lateral_m = y_m;
  o.vertical_m = z_m;
  o.box.extent_m = Eigen::Vector3d(length_m, across_m, 0.005);
  o.height_m = height_m;
  return o;
}

TEST(Class, ACableSeenAsARowOfShortFragmentsIsACable) {
  std::vector<Obstacle> obs;
  for (int k = 0; k < 6; ++k) obs.push_back(fragment(120.0 + 0.45 * k, 0.15, 0.40, 7.70, 0.02, 0.05));
  obs.push_back(fragment(121.0, 0.05, -1.20, 7.40, 0.01, 0.08));  // a bolt elsewhere in the section
  classify_chains(obs, FeatureConfig{});
  for (int k = 0; k < 6; ++k) EXPECT_EQ(obs[static_cast<size_t>(k)].obstacle_class, kCable) << k;
  EXPECT_EQ(obs[6].obstacle_class, kRaised);
}

TEST(Class, AWireLeavingTheLiningIsAnAnchorSectionBesideTheLiningAndBesideTheMast) {
  // Beside an antenna its height above the lining rises 0.1 m per metre; beside the mast (where the
  // filter's lining is the wire itself) its course across the section does.
  std::vector<Obstacle> lining_side, mast_side;
  for (int k = 0; k < 6; ++k) {
    lining_side.push_back(fragment(120.0 + 0.45 * k, 0.15, 0.40, 7.70 - 0.045 * k, 0.02, 0.05 + 0.045 * k));
    mast_side.push_back(fragment(120.0 + 0.45 * k, 0.15, 0.96 + 0.045 * k, 5.97 + 0.045 * k, 0.02, 0.0, 0));
  }
  classify_chains(lining_side, FeatureConfig{});
  classify_chains(mast_side, FeatureConfig{});
  for (const auto& o : lining_side) EXPECT_EQ(o.obstacle_class, kAnchor);
  for (const auto& o : mast_side) EXPECT_EQ(o.obstacle_class, kAnchor);
}

TEST(Class, BoltsInARowOrInARingStayRaisedObjects) {
  // Two bolts 0.5 m apart along the track (a chain shorter than a cable's 0.8 m), and a ring of bolts
  // a metre apart around the arch at one chainage (too thin to be a frame's parts).
  std::vector<Obstacle> obs{fragment(120.0, 0.03, 0.40, 7.70, 0.015, 0.10), fragment(120.5, 0.03, 0.40, 7.70, 0.015, 0.10)};
  for (int k = 0; k < 4; ++k) obs.push_back(fragment(130.0, 0.03, -1.5 + 1.0 * k, 7.3 + 0.2 * k, 0.015, 0.08));
  classify_chains(obs, FeatureConfig{});
  for (const auto& o : obs) EXPECT_EQ(o.obstacle_class, kRaised);
}

TEST(Class, PartsOfACatenaryFrameSideBySideAcrossTheSectionAreAFrame) {
  // Far ahead a frame is a few fragments of its tubes and plates, each alone like a bracket, at one
  // chainage a metre apart across the section; a bracket 3 m further on stays a bracket.
  std::vector<Obstacle> obs;
  for (int k = 0; k < 3; ++k) obs.push_back(fragment(140.0 + 0.02 * k, 0.12, -0.7 + 0.9 * k, 7.8 - 0.1 * k, 0.06, 0.12));
  obs.push_back(fragment(143.0, 0.10, 0.30, 7.70, 0.06, 0.12));
  classify_chains(obs, FeatureConfig{});
  for (int k = 0; k < 3; ++k) EXPECT_EQ(obs[static_cast<size_t>(k)].obstacle_class, kFrame) << k;
  EXPECT_EQ(obs[3].obstacle_class, kRaised);
}

TEST(Class, ThinFragmentsBesideAFrameAreItsPartsAndABoltFurtherOnIsNot) {
  // A frame's tube seen end-on far ahead is a thin fragment, too thin to join the wide parts side by
  // side; beside a frame (its span along the track within 0.15 m, within 1.2 m across) it is a part of
  // it. A thin bolt 0.5 m further along, or 2 m away across the section, stays a bolt.
  std::vector<Obstacle> obs;
  for (int k = 0; k < 3; ++k) obs.push_back(fragment(140.0 + 0.02 * k, 0.12, -0.7 + 0.9 * k, 7.8 - 0.1 * k, 0.06, 0.12));
  obs.push_back(fragment(140.05, 0.04, 0.6, 7.6, 0.012, 0.10));   // a tube's end, beside the frame
  obs.push_back(fragment(140.65, 0.03, 0.6, 7.6, 0.012, 0.10));   // a bolt 0.5 m beyond it
  obs.push_back(fragment(140.05, 0.03, -2.7, 6.9, 0.012, 0.10));  // a bolt 2 m across
  classify_chains(obs, FeatureConfig{});
  for (int k = 0; k < 4; ++k) EXPECT_EQ(obs[static_cast<size_t>(k)].obstacle_class, kFrame) << k;
  EXPECT_EQ(obs[4].obstacle_class, kRaised);
  EXPECT_EQ(obs[5].obstacle_class, kRaised);
}

TEST(Class, WideFragmentsBesideAnAnchorSectionArePartsOfItAndAFrameElsewhereIsAFrame) {
  // A wire rising from the lining (a chain of thin fragments, an anchor section); where it nears the
  // anchor point its wires diverge: wide fragments side by side across the section, as a frame's, and
  // a small one, beside the chain's last fragment. The same wide parts 10 m further on, with no wire
  // beside them, are a frame.
  std::vector<Obstacle> obs;
  for (int k = 0; k < 6; ++k) obs.push_back(fragment(120.0 + 0.45 * k, 0.15, 0.40, 7.70 - 0.045 * k, 0.02, 0.05 + 0.045 * k));
  for (int k = 0; k < 3; ++k) obs.push_back(fragment(122.30 + 0.02 * k, 0.12, 0.10 + 0.3 * k, 7.4 - 0.05 * k, 0.06, 0.30));
  obs.push_back(fragment(122.35, 0.03, 0.45, 7.40, 0.012, 0.25));
  for (int k = 0; k < 3; ++k) obs.push_back(fragment(132.30 + 0.02 * k, 0.12, 0.10 + 0.3 * k, 7.4 - 0.05 * k, 0.06, 0.30));
  classify_chains(obs, FeatureConfig{});
  for (int k = 0; k < 10; ++k) EXPECT_EQ(obs[static_cast<size_t>(k)].obstacle_class, kAnchor) << k;
  for (int k = 10; k < 13; ++k) EXPECT_EQ(obs[static_cast<size_t>(k)].obstacle_class, kFrame) << k;
}

// An anchor's wires side by side in one cluster: long along the track, too wide for a cable, rising
// from the lining: an anchor section (no frame is long along the track). The same wires level with
// the lining are not.
TEST(Class, WiresSideBySideRisingFromTheLiningAreAnAnchorSectionLevelOnesAreNot) {
  const envelope::SweptEnvelope env(risk_test::demo_envelope());
  for (const double rise : {0.10, 0.0}) {
    std::vector<densify::DensePoint> map;
    std::vector<envelope::ZonePoint> zone;
    std::vector<cluster::Candidate> candidates;
    cluster::Clusters clusters;
    clusters.members.emplace_back();
    for (int w = 0; w < 2; ++w) {
      for (int k = 0; k <= 100; ++k) {
        const float s = 6.0f + 0.02f * static_cast<float>(k), y = 0.25f * static_cast<float>(w), z = 7.70f - static_cast<float>(rise) * (s - 6.0f);
        const auto i = static_cast<uint32_t>(map.size());
        map.push_back({Eigen::Vector3f(s, y, z), 0, 100, 0, 1, 0});
        zone.push_back({i, 1, 2, 0, true, s, s - 0.75f, y, z, -0.01f, 1.0f});
        candidates.push_back({i, true, true, false, false, 2, -0.01f, 0.10f, static_cast<float>(0.05 + rise * (s - 6.0)), 0.01f});
        clusters.members.back().push_back(i);
      }
    }
    const Context ctx{map, zone, candidates, &env, 100.0, 0.0};
    const auto obs = describe(clusters, ctx, FeatureConfig{});
    ASSERT_EQ(obs.size(), 1u);
    if (rise > 0) {
      EXPECT_EQ(obs[0].obstacle_class, kAnchor);
    } else {
      EXPECT_NE(obs[0].obstacle_class, kAnchor);
    }
  }
}

// A point of the lining before antenna 2 (travelling forwards, the arm's front 0.75 m behind x = 0):
// its map point and its zone entry, whose clearance the test sets.
envelope::ZonePoint& add_point(std::vector<densify::DensePoint>& map, std::vector<envelope::ZonePoint>& zone, float x, float y, float z) {
  densify::DensePoint d{};
  d.xyz_m = Eigen::Vector3f(x, y, z);
  map.push_back(d);
  envelope::ZonePoint q{};
  q.index = static_cast<uint32_t>(map.size() - 1);
  q.direction = 1;
  q.contour = 2;
  q.s_m = x;
  q.ahead_m = x - 0.75f;
  q.y_m = y;
  q.z_m = z;
  return zone.emplace_back(q);
}

TEST(Class, TheLiningsNoiseInsideTheMarginIsTheLiningAndABoltOnItIsABolt) {
  // Antenna 2 raised by 55 mm (a section narrowed by 55 mm: a transition's surface 45-50 mm from it,
  // beyond the 30 mm margin). The lining's range noise carries a scatter of its points inside the
  // margin, 15-25 mm out of its model: a cluster of only such points is the lining itself, a change of
  // cross-section, however it is shaped (in a generated run such scatters were hundreds of fragments a
  // cycle, bolts or, long along the track, cables). A 20 mm bolt 80 mm out of that lining, 6 m ahead,
  // stands out of it by more than the noise: a raised object, though most of its returns, blended with
  // the lining near its foot, are like the lining's noise.
  auto env_cfg = risk_test::demo_envelope();
  for (auto& v : env_cfg.actuators[2].contour_m) v += Eigen::Vector2d(0.3906, 0.9205) * 0.055;
  const envelope::SweptEnvelope env(env_cfg);
  const double lining_z = 7.891, x0 = 6.75;
  // Each patch as classified, before the patches of one change are one (merge_lining_patches).
  pipeline::DetectionConfig cfg;
  cfg.features.patch_gap_m = 0;
  int patches = 0, lining = 0;
  for (uint64_t seed = 1; seed <= 4; ++seed) {
    risk_test::SceneConfig scene;
    scene.seed = seed;
    scene.boxes.push_back({{x0, -0.01, lining_z - 0.08}, {x0 + 0.02, 0.01, lining_z + 0.02}});
    pipeline::DetectionWorkspace ws;
    const auto d = pipeline::detect_obstacles(risk_test::make_dense_map(scene), env, {1, 0.0}, 100.0, cfg, ws);
    // The bolt: the largest cluster at its place (beside it the lining's noise makes patches too).
    const Obstacle* bolt = nullptr;
    for (const auto& o : d.obstacles)
      if (o.actuator == 2 && std::abs(o.chainage_m - (100 + x0 + 0.01)) < 0.1 && std::abs(o.lateral_m) < 0.05 && (!bolt || o.points > bolt->points)) bolt = &o;
    ASSERT_TRUE(bolt) << "seed " << seed;
    EXPECT_EQ(bolt->obstacle_class, kRaised) << "seed " << seed << ": the bolt, " << bolt->points << " points";
    for (const auto& o : d.obstacles) {
      if (o.actuator != 2 || &o == bolt) continue;
      ++patches;
      lining += o.obstacle_class == kLining;
    }
  }
  // Not every patch: far ahead, where the lining's model is the fallback, a few of its points stand out
  // of it by more than the noise (a patch of them was a raised object before this rule as well).
  ASSERT_GT(patches, 40) << "the lining's noise reaches inside the margin";
  EXPECT_GE(lining, 0.9 * patches) << lining << " of " << patches << " patches of the lining's noise are the lining";
}

// Antenna 2 raised by 80 mm: the lining 20 mm from it, inside the 30 mm margin, so every point of it
// there is a candidate (the lining itself reaching in, a patch). A 40 x 40 mm block standing 50 mm out
// of that lining 6 m ahead, 26 mm inside the antenna's plain contour, is an object of its own, at its
// clearance: it had been one cluster with the 13,000 points of the patch, whose clearance is the
// lining's, and was not reported at all. Without the block nothing but the lining is reported there.
TEST(Class, AnObjectStandingOnALiningInsideTheMarginIsItsOwnObstacle) {
  auto env_cfg = risk_test::demo_envelope();
  for (auto& v : env_cfg.actuators[2].contour_m) v += Eigen::Vector2d(0.3906, 0.9205) * 0.080;
  const envelope::SweptEnvelope env(env_cfg);
  const double lining_z = 7.891, x0 = 6.0, proud_m = 0.050;
  const double truth_m = env.working().clearance({0.0, lining_z - proud_m}).plain_m;
  ASSERT_LT(truth_m, -0.02) << "the block reaches into the antenna's plain contour";
  const pipeline::DetectionConfig cfg;
  for (uint64_t seed = 1; seed <= 4; ++seed) {
    for (const bool block : {true, false}) {
      risk_test::SceneConfig scene;
      scene.seed = seed;
      if (block) scene.boxes.push_back({{x0, -0.02, lining_z - proud_m}, {x0 + 0.04, 0.02, lining_z + 0.02}});
      pipeline::DetectionWorkspace ws;
      const auto d = pipeline::detect_obstacles(risk_test::make_dense_map(scene), env, {1, 0.0}, 100.0, cfg, ws);
      const Obstacle* object = nullptr;
      int lining = 0;
      for (const auto& o : d.obstacles) {
        if (o.actuator != 2) continue;
        lining += o.obstacle_class == kLining;
        const bool there = std::abs(o.chainage_m - (100 + x0 + 0.02)) < 0.3 && std::abs(o.lateral_m) < 0.1;
        if (there && o.obstacle_class != kLining && (!object || o.clearance_m < object->clearance_m)) object = &o;
      }
      EXPECT_GT(lining, 0) << "seed " << seed << ": the lining inside the margin is reported";
      if (!block) {
        EXPECT_FALSE(object) << "seed " << seed << ": without the block, " << object->points << " points there are an object";
        continue;
      }
      ASSERT_TRUE(object) << "seed " << seed << ": the block is not reported";
      EXPECT_NEAR(object->clearance_m, truth_m, 0.01) << "seed " << seed << ": " << object->points << " points";
    }
  }
}

// A deep transition's surface over a whole antenna's width near the arm: thousands of points inside
// the margin, not proud of the lining, and a few in the band that stand out of it (the lining's
// roughness and joints at its edges; 16 of 28,000 in a generated run). It is the lining, a change of
// cross-section; it was a catenary frame or an anchor section while a single seed in the band made
// it an object. An object it stays when more than a hundredth of its seeds stand out in the band.
TEST(Class, TheLiningInsideTheMarginIsTheLiningThoughAFewOfItsSeedsStandOutInTheBand) {
  const envelope::SweptEnvelope env(risk_test::demo_envelope());
  // 2 m x 0.2 m of lining beside antenna 2, 10 mm from it, 8-10 m ahead: 2000 points.
  std::vector<densify::DensePoint> map;
  std::vector<envelope::ZonePoint> zone;
  for (int i = 0; i < 100; ++i) {
    for (int j = 0; j < 20; ++j) {
      add_point(map, zone, 8.0f + 0.02f * static_cast<float>(i), -0.1f + 0.01f * static_cast<float>(j), 7.80f).clearance_m = 0.010f;
    }
  }
  auto classify_with = [&](int in_band, double share) {
    std::vector<cluster::Candidate> cand;
    cluster::Clusters clusters;
    clusters.members.emplace_back();
    for (uint32_t k = 0; k < zone.size(); ++k) {
      // The band's seeds spread along the patch's edge; the others a millimetre or two off the lining.
      const bool band = static_cast<int>(k / 20) < in_band && k % 20 == 0;
      cand.push_back({k, true, !band, false, false, 2, band ? 0.035f : 0.010f, 0.010f,
                      band ? 0.025f : 0.001f * static_cast<float>(k % 3), 0.008f});
      clusters.members[0].push_back(k);
    }
    const features::Context ctx{map, zone, cand, &env, 100.0, 0.0};
    FeatureConfig cfg;
    cfg.lining_intrusion_share = share;
    const auto obs = describe(clusters, ctx, cfg, 1);
    return obs.at(0).obstacle_class;
  };
  EXPECT_EQ(classify_with(16, FeatureConfig{}.lining_intrusion_share), kLining);
  EXPECT_NE(classify_with(16, 1.0), kLining) << "every seed inside the margin, as before";
  EXPECT_NE(classify_with(50, FeatureConfig{}.lining_intrusion_share), kLining) << "2.5 % of its seeds stand out in the band";
  EXPECT_EQ(classify_with(0, 1.0), kLining);
}

// Far ahead a narrowing inside the margin is seen as a scatter of small fragments, and the few points
// that fragments of its noise hold are its near tail: 16-30 mm out of the lining's model, less than a
// band seed must stand out but more than the lining_like_m a fragment's median may. Every seed there
// stands for the lining (lining_surface): the fragment is the lining, at the model's clearance. They
// were raised objects and frames, reported 2 cm too near, and the tracker held that (sections_load).
// Seeds standing out of the lining by more than a band seed (a bolt's top, three points) make it an object.
TEST(Class, AFragmentOfOnlyTheLiningsNearNoiseTailInsideTheMarginIsTheLiningAtItsModel) {
  const envelope::SweptEnvelope env(risk_test::demo_envelope());
  std::vector<densify::DensePoint> map;
  std::vector<envelope::ZonePoint> zone;
  constexpr float kLining_m = -0.010f, kSigma_m = 0.012f;  // inside the 30 mm margin; a band seed stands 42 mm out
  for (int i = 0; i < 10; ++i) {
    add_point(map, zone, 15.0f + 0.03f * static_cast<float>(i), 0.01f * static_cast<float>(i % 3), 7.80f);
  }
  auto describe_with = [&](bool bolt_top) {
    std::vector<cluster::Candidate> cand;
    cluster::Clusters clusters;
    clusters.members.emplace_back();
    for (uint32_t k = 0; k < zone.size(); ++k) {
      const bool top = bolt_top && k >= 3 && k <= 5;
      const float proud_m = top ? 0.060f : 0.016f + 0.0015f * static_cast<float>(k);
      cand.push_back({k, true, true, false, false, 2, kLining_m - proud_m, kLining_m, proud_m, kSigma_m, !top, kLining_m});
      zone[k].clearance_m = kLining_m - proud_m;
      clusters.members[0].push_back(k);
    }
    const features::Context ctx{map, zone, cand, &env, 100.0, 0.0};
    return describe(clusters, ctx, FeatureConfig{}, 1).at(0);
  };
  const Obstacle lining = describe_with(false);
  EXPECT_EQ(lining.obstacle_class, kLining);
  EXPECT_NEAR(lining.clearance_m, kLining_m, 0.005) << "the lining's model, not its noise's near tail (16-30 mm nearer)";
  const Obstacle bolt = describe_with(true);
  EXPECT_NE(bolt.obstacle_class, kLining) << "seeds standing out of the lining by more than a band seed";
  EXPECT_LT(bolt.clearance_m, kLining_m - 0.05) << "its top counts";
}

// A thin bolt standing on the lining above antenna 2, 6 m ahead, of which the zone holds points spread
// evenly over its height but none at its top (few beams meet a thin object's tip): the nearest of
// them lies 12 mm short of it, the second nearest (the clearance's rank) 24 mm. Points are made
// directly, with the envelope's exact clearances. tip_m: the top's distance out of the lining.
struct ThinBolt {
  std::vector<densify::DensePoint> map;
  std::vector<envelope::ZonePoint> zone;
  std::vector<cluster::Candidate> candidates;
  cluster::Clusters clusters;
  double lining_m = 0, tip_clearance_m = 0;
};
ThinBolt thin_bolt(const envelope::SweptEnvelope& env, const std::vector<double>& proud_of_points_m, double tip_m) {
  ThinBolt b;
  const double lining_z = 7.891;
  b.lining_m = env.working().clearance({0.0, lining_z}).plain_m;
  b.tip_clearance_m = env.working().clearance({0.0, lining_z - tip_m}).plain_m;
  b.clusters.members.emplace_back();
  for (size_t i = 0; i < proud_of_points_m.size(); ++i) {
    const auto y = static_cast<float>(0.002 * static_cast<double>(i % 3) - 0.002);
    const auto z = static_cast<float>(lining_z - proud_of_points_m[i]);
    auto& q = add_point(b.map, b.zone, 6.75f + 0.003f * static_cast<float>(i % 2), y, z);
    const double clearance = env.working().clearance({y, z}).plain_m;
    q.clearance_m = static_cast<float>(clearance);
    const auto k = static_cast<uint32_t>(b.zone.size() - 1);
    b.candidates.push_back({k, true, clearance < env.margin_m(), false, false, 2, static_cast<float>(clearance), static_cast<float>(b.lining_m),
                            static_cast<float>(b.lining_m - clearance), 0.010f, false, static_cast<float>(b.lining_m), false});
    b.clusters.members[0].push_back(k);
  }
  return b;
}

TEST(Tip, AThinBoltsTopBeyondItsPointsIsItsClearanceOnceItIsARaisedObject) {
  const envelope::SweptEnvelope env(risk_test::demo_envelope());
  // 100 mm out of the lining, touching the antenna's face; six points 12-72 mm below its top.
  const ThinBolt b = thin_bolt(env, {0.088, 0.076, 0.064, 0.052, 0.040, 0.028}, 0.100);
  const Context ctx{b.map, b.zone, b.candidates, &env, 100.0, 0.0};
  const std::vector<Obstacle> described = describe(b.clusters, ctx, FeatureConfig{}, 1);
  ASSERT_EQ(described.size(), 1u);
  ASSERT_EQ(described[0].obstacle_class, kRaised);
  EXPECT_GT(described[0].clearance_m - b.tip_clearance_m, 0.02) << "its points' own clearance lies short of its top";

  std::vector<Obstacle> obs = described;
  extend_thin_tops(obs);
  const Obstacle& bolt = obs[0];
  EXPECT_NEAR(bolt.clearance_m, b.tip_clearance_m, 0.005) << "the top estimated from the points' spread";
  const double deeper_m = described[0].clearance_m - bolt.clearance_m;
  EXPECT_NEAR(bolt.clearance_now_m, described[0].clearance_now_m - deeper_m, 1e-9);
  EXPECT_EQ(bolt.height_m, described[0].height_m) << "as measured: what the notice compares";
  // Its centre half its height out of the lining: out along the lining's normal by half the difference.
  const Eigen::Vector2d moved(bolt.lateral_m - described[0].lateral_m, bolt.vertical_m - described[0].vertical_m);
  EXPECT_NEAR(moved.dot(bolt.tip_normal_yz.cast<double>()), 0.5 * deeper_m, 1e-6);
  EXPECT_NEAR(moved.norm(), 0.5 * deeper_m, 1e-6);
  EXPECT_NEAR((bolt.centroid_m - described[0].centroid_m).norm(), 0.5 * deeper_m, 1e-6);
  // The top leads its profile, where its clearance says: the decision plans against it.
  ASSERT_EQ(bolt.profile_yz_m.size(), described[0].profile_yz_m.size() + 1);
  EXPECT_NEAR(env.working().clearance(bolt.profile_yz_m.front().cast<double>()).plain_m, bolt.clearance_m, 0.003);
  EXPECT_EQ(bolt.profile_yz_m.back(), described[0].profile_yz_m.back());

  // Standing out of the nominal lining (too few points to model it there), not of a model of it: far
  // ahead at a change of cross-section, such "bolts" were the lining's own fragments. No top.
  ThinBolt nominal = b;
  for (auto& c : nominal.candidates) c.lining_nominal = true;
  const Context nominal_ctx{nominal.map, nominal.zone, nominal.candidates, &env, 100.0, 0.0};
  const Obstacle unmodelled = describe(nominal.clusters, nominal_ctx, FeatureConfig{}, 1).at(0);
  EXPECT_FALSE(std::isfinite(unmodelled.tip_clearance_m));
  // Nor out of a lining that itself lies inside the margin (there such "bolts" were a change's edges).
  ThinBolt inside = b;
  for (auto& c : inside.candidates) c.lining_clearance_m = 0.5f * static_cast<float>(env.margin_m());
  const Context inside_ctx{inside.map, inside.zone, inside.candidates, &env, 100.0, 0.0};
  EXPECT_FALSE(std::isfinite(describe(inside.clusters, inside_ctx, FeatureConfig{}, 1).at(0).tip_clearance_m));

  // A fragment of a cable is a thin "raised object" until classify_chains: as a cable it stays as seen.
  std::vector<Obstacle> cable = described;
  cable[0].obstacle_class = kCable;
  extend_thin_tops(cable);
  EXPECT_EQ(cable[0].clearance_m, described[0].clearance_m);
  EXPECT_EQ(cable[0].profile_yz_m, described[0].profile_yz_m);
}

TEST(Tip, OneStrayReturnOutOfTheLiningDoesNotSetATop) {
  // Three returns at the lining's noise, 20-24 mm out of it, and one 60 mm out (a stray, as beside a
  // bolt's foot): the clearance's rank leaves the stray out, and so does the spread the top is
  // estimated from; it moves by twice the noise's own spread at most, and never to the stray.
  const envelope::SweptEnvelope env(risk_test::demo_envelope());
  const ThinBolt b = thin_bolt(env, {0.060, 0.024, 0.022, 0.020}, 0.060);
  const Context ctx{b.map, b.zone, b.candidates, &env, 100.0, 0.0};
  std::vector<Obstacle> obs = describe(b.clusters, ctx, FeatureConfig{}, 1);
  ASSERT_EQ(obs.size(), 1u);
  ASSERT_EQ(obs[0].obstacle_class, kRaised);
  std::vector<double> clearance, proud;
  for (const auto& c : b.candidates) clearance.push_back(c.clearance_m), proud.push_back(c.proud_m);
  std::sort(clearance.begin(), clearance.end());
  std::sort(proud.begin(), proud.end());
  const double seen_m = obs[0].clearance_m;
  EXPECT_NEAR(seen_m, clearance[1], 1e-6) << "the second nearest";
  extend_thin_tops(obs);
  const double noise_spread_m = proud[2] - proud[0];  // the three at the noise
  EXPECT_LT(noise_spread_m, 0.005);
  EXPECT_LE(seen_m - obs[0].clearance_m, 2 * noise_spread_m + 1e-6);
  EXPECT_GT(obs[0].clearance_m, clearance[0] + 0.02) << "nowhere near the stray's";
}

TEST(Shadow, BlendedReturnsBeyondABoltJoinItAndEverythingElseStaysAsItWas) {
  // A bolt 100 mm proud at 120.00-120.03 m; 0.2 m beyond it a cluster of its blends (nearer the lining,
  // so less proud and further from the envelope); a second, taller bolt 0.3 m beyond; a cluster beyond
  // that is nearer the envelope than the first bolt (a part of something, not a blend of the bolt).
  auto with_profile = [](Obstacle o, double clearance_m, float y) {
    o.clearance_m = o.clearance_now_m = clearance_m;
    o.profile_yz_m = {Eigen::Vector2f(y, 7.7f), Eigen::Vector2f(y + 0.01f, 7.71f)};
    return o;
  };
  std::vector<Obstacle> obs{with_profile(fragment(120.00, 0.03, 0.40, 7.70, 0.02, 0.10), -0.010, 0.40f),
                            with_profile(fragment(120.20, 0.06, 0.41, 7.72, 0.02, 0.05), 0.030, 0.41f),
                            with_profile(fragment(120.33, 0.03, 0.40, 7.70, 0.02, 0.15), -0.050, 0.42f),
                            with_profile(fragment(120.20, 0.05, 0.40, 7.70, 0.02, 0.08), -0.020, 0.43f)};
  obs[0].points = 20;
  obs[1].points = obs[2].points = obs[3].points = 5;
  absorb_blend_shadows(obs, FeatureConfig{}.shadow_reach_m);
  ASSERT_EQ(obs.size(), 3u);
  EXPECT_EQ(obs[0].points, 25);
  EXPECT_NEAR(obs[0].chainage_far_m, 120.26, 1e-9);
  EXPECT_NEAR(obs[0].clearance_m, -0.010, 1e-9);
  EXPECT_NEAR(obs[0].lateral_m, 0.40, 1e-9);  // its own position
  EXPECT_EQ(obs[0].profile_yz_m.size(), 4u);
  // The taller bolt and the nearer part are what they were, profiles and all.
  EXPECT_NEAR(obs[1].clearance_m, -0.050, 1e-9);
  EXPECT_NEAR(obs[2].clearance_m, -0.020, 1e-9);
  EXPECT_EQ(obs[1].profile_yz_m.size(), 2u);
  EXPECT_EQ(obs[2].profile_yz_m.size(), 2u);
  // shadow_reach_m 0: nothing joins.
  std::vector<Obstacle> two{with_profile(fragment(120.00, 0.03, 0.40, 7.70, 0.02, 0.10), -0.010, 0.40f),
                            with_profile(fragment(120.20, 0.06, 0.41, 7.72, 0.02, 0.05), 0.030, 0.41f)};
  two[0].points = 20;
  absorb_blend_shadows(two, 0.0);
  EXPECT_EQ(two.size(), 2u);
}

// Blends beside an anchor's wires (three returns 0.32 m from them, reported as an obstacle of their
// own while the anchor alarmed) join the wires; a stray outside the wires' span, nearer the envelope
// than they are, beside another actuator or beyond the reach stays its own.
TEST(Stray, AFewReturnsBesideAWireWithinItsSpanJoinItAndOthersStayTheirOwn) {
  auto part = [](Obstacle o, int points, double clearance_m, float y, float z) {
    o.points = points;
    o.clearance_m = o.clearance_now_m = clearance_m;
    o.profile_yz_m = {Eigen::Vector2f(y, z), Eigen::Vector2f(y + 0.01f, z + 0.01f)};
    return o;
  };
  Obstacle wire = part(fragment(160.0, 4.0, 1.40, 6.67, 0.02, 0.10, 1), 800, -0.124, 1.40f, 6.67f);
  wire.obstacle_class = kAnchor;
  std::vector<Obstacle> obs{part(fragment(162.50, 0.11, 1.56, 6.91, 0.002, 0.05, 1), 3, -0.116, 1.56f, 6.91f),  // the blends
                            wire,
                            part(fragment(163.50, 0.05, 1.56, 6.91, 0.01, 0.05, 1), 3, -0.130, 1.56f, 6.91f),  // nearer
                            part(fragment(165.00, 0.05, 1.56, 6.91, 0.01, 0.05, 1), 3, -0.110, 1.56f, 6.91f),  // beyond its span
                            part(fragment(162.00, 0.05, 1.56, 6.91, 0.01, 0.05, 2), 3, -0.110, 1.56f, 6.91f),  // another actuator
                            part(fragment(163.00, 0.05, 1.98, 6.91, 0.01, 0.05, 1), 3, -0.110, 1.98f, 6.91f),  // 0.62 m away
                            part(fragment(161.00, 0.05, 1.56, 6.91, 0.01, 0.05, 1), 6, -0.110, 1.56f, 6.91f)};  // too many points
  const FeatureConfig cfg;
  absorb_strays(obs, cfg.stray_points, cfg.stray_reach_m);
  ASSERT_EQ(obs.size(), 6u);
  EXPECT_EQ(obs[0].points, 803);  // the wire, first now, with the blends' points and profile
  EXPECT_EQ(obs[0].profile_yz_m.size(), 4u);
  EXPECT_NEAR(obs[0].clearance_m, -0.124, 1e-12);
  EXPECT_NEAR(obs[0].lateral_m, 1.40, 1e-12);
  EXPECT_NEAR(obs[1].clearance_m, -0.130, 1e-12);
  EXPECT_NEAR(obs[2].chainage_near_m, 165.00, 1e-12);
  EXPECT_EQ(obs[3].actuator, 2);
  EXPECT_NEAR(obs[4].lateral_m, 1.98, 1e-12);
  EXPECT_EQ(obs[5].points, 6);
  // Beside a raised object (a bolt's blends are absorb_blend_shadows' case) or with reach 0: nothing joins.
  std::vector<Obstacle> bolt{wire, part(fragment(162.50, 0.11, 1.56, 6.91, 0.002, 0.05, 1), 3, -0.116, 1.56f, 6.91f)};
  bolt[0].obstacle_class = kRaised;
  absorb_strays(bolt, cfg.stray_points, cfg.stray_reach_m);
  EXPECT_EQ(bolt.size(), 2u);
  bolt[0].obstacle_class = kAnchor;
  absorb_strays(bolt, cfg.stray_points, 0.0);
  EXPECT_EQ(bolt.size(), 2u);
}

// A change of cross-section near the margin is a scatter of patches of the lining (750 a cycle on a
// generated run, 2.6 s cycles): the patches of one actuator and direction in a row along the track
// are one change, reported where its deepest patch is, with all of their points, span and profile
// cells, and the 5 % quantile of their clearances; another actuator's, the other direction's, those beyond the gap and a bolt on the change
// stay their own.
TEST(Patch, ALiningChangesPatchesInARowAreOneChangeAtItsDeepestPatch) {
  auto patch = [](double near_m, int actuator, double clearance_m, float y) {
    Obstacle o = fragment(near_m, 0.10, y, 7.70, 0.03, 0.0, actuator);
    o.obstacle_class = kLining;
    o.clearance_m = clearance_m;
    o.clearance_now_m = clearance_m + 0.5;
    o.distance_ahead_m = near_m - 100.0;
    o.profile_yz_m = {Eigen::Vector2f(y, 7.70f), Eigen::Vector2f(y + 0.012f, 7.71f)};
    return o;
  };
  std::vector<Obstacle> obs;
  std::set<std::pair<int, int>> cells;  // every profile cell of antenna 1's row
  int row_points = 0;
  for (int k = 0; k < 40; ++k) {  // 120.0 .. 128.0 m, 0.1 m gaps; the deepest at 124.0 m
    const float y = 1.40f + 0.013f * static_cast<float>(k % 7);
    obs.push_back(patch(120.0 + 0.2 * k, 1, k == 20 ? -0.025 : -0.002 * (k % 5), y));
    for (const auto& q : obs.back().profile_yz_m)
      cells.insert({static_cast<int>(std::floor(q.x() / kProfileCell_m)), static_cast<int>(std::floor(q.y() / kProfileCell_m))});
    row_points += obs.back().points;
  }
  obs.push_back(patch(124.0, 2, -0.030, 3.0f));  // antenna 2's
  obs.push_back(patch(124.3, 2, -0.010, 3.0f));
  obs.push_back(patch(129.0, 1, -0.010, 1.4f));  // 1.1 m beyond the row
  obs.push_back(patch(124.1, 1, -0.010, 1.4f));
  obs.back().direction = -1;                     // ahead of end B
  Obstacle bolt = fragment(124.05, 0.02, 1.45, 7.70, 0.01, 0.08, 1);
  bolt.clearance_m = -0.05;
  obs.push_back(bolt);
  const FeatureConfig cfg;
  std::vector<Obstacle> none = obs;
  FeatureConfig off;
  off.patch_gap_m = 0;
  merge_lining_patches(none, off);
  EXPECT_EQ(none.size(), obs.size());
  merge_lining_patches(obs, cfg);
  ASSERT_EQ(obs.size(), 5u);
  const Obstacle& row = obs[0];
  EXPECT_EQ(row.obstacle_class, kLining);
  EXPECT_EQ(row.actuator, 1);
  // Its clearances: the 5 % quantile of the 40 patches' (the third least), not the one deepest patch's.
  EXPECT_NEAR(row.clearance_m, -0.008, 1e-12);
  EXPECT_NEAR(row.clearance_now_m, 0.492, 1e-12);
  EXPECT_NEAR(row.chainage_m, 124.05, 1e-9);  // the deepest patch's position
  EXPECT_NEAR(row.lateral_m, 1.40f + 0.013f * 6, 1e-6);
  EXPECT_NEAR(row.chainage_near_m, 120.0, 1e-9);
  EXPECT_NEAR(row.chainage_far_m, 127.9, 1e-9);
  EXPECT_NEAR(row.distance_ahead_m, 20.0, 1e-9);
  EXPECT_EQ(row.points, row_points);
  std::set<std::pair<int, int>> merged;
  for (const auto& q : row.profile_yz_m)
    EXPECT_TRUE(merged.insert({static_cast<int>(std::floor(q.x() / kProfileCell_m)), static_cast<int>(std::floor(q.y() / kProfileCell_m))}).second);
  EXPECT_EQ(merged, cells);
  EXPECT_EQ(obs[1].actuator, 2);  // antenna 2's two: one change, of two patches the nearer's clearance
  EXPECT_NEAR(obs[1].clearance_m, -0.030, 1e-12);
  EXPECT_NEAR(obs[1].chainage_far_m, 124.4, 1e-9);
  EXPECT_NEAR(obs[2].chainage_near_m, 129.0, 1e-12);
  EXPECT_EQ(obs[3].direction, -1);
  EXPECT_EQ(obs[4].obstacle_class, kRaised);
  EXPECT_NEAR(obs[4].clearance_m, -0.05, 1e-12);
}

// A retracted arm's nearest obstacle part lies in its retraction corridor: an obstacle's "now"
// clearance takes what the corridors hold at its chainage (within the reach), never rises, and the
// clearance at the working position stays its own.
TEST(Corridor, AnObstaclesNowClearanceTakesTheCorridorsPartsAtItsChainage) {
  std::vector<Obstacle> obs{fragment(120.00, 0.25, 0.0, 7.85, 0.10, 0.14), fragment(130.00, 0.05, 0.4, 7.80, 0.02, 0.10),
                            fragment(140.00, 0.05, 0.4, 7.80, 0.02, 0.10)};
  for (auto& o : obs) o.clearance_m = -0.02, o.clearance_now_m = 0.40, o.direction = 1;
  Obstacle tube = fragment(120.30, 0.10, -0.3, 7.10, 0.05, 0.0), far = fragment(130.30, 0.10, -0.3, 7.10, 0.05, 0.0),
           reverse = fragment(140.00, 0.05, -0.3, 7.10, 0.05, 0.0), beyond = tube;
  tube.clearance_now_m = 0.25;      // 0.05 m beyond the frame's far end: within the 0.15 m reach
  far.clearance_now_m = 0.10;       // 0.25 m beyond the bolt's: not its part
  reverse.clearance_now_m = 0.05;   // at the third one's chainage, but ahead of the other end
  beyond.clearance_now_m = 0.90;    // farther than the frame's own: changes nothing
  tube.direction = far.direction = beyond.direction = 1;
  reverse.direction = -1;
  include_corridor_parts(obs, {tube, far, reverse, beyond}, 0.15);
  EXPECT_DOUBLE_EQ(obs[0].clearance_now_m, 0.25);
  EXPECT_DOUBLE_EQ(obs[1].clearance_now_m, 0.40);
  EXPECT_DOUBLE_EQ(obs[2].clearance_now_m, 0.40);
  for (const auto& o : obs) EXPECT_DOUBLE_EQ(o.clearance_m, -0.02);
}

// Through the detection: a bracket intruding into antenna 2's envelope 10 m ahead and, at its chainage,
// a block in antenna 2's retraction corridor (0.8 m along it from the antenna's outer face). With
// antenna 2 retracted 500 mm, the bracket's "now" clearance is the block's (each point's exact
// distance to the posed envelope), not the bracket's own, which the retraction took 0.5 m away; a
// block 2 m further along the track leaves it its own.
TEST(Corridor, ARetractedArmsNowClearanceIsThatOfTheCorridorsPartBesideTheObstacle) {
  const double lining_z = 7.891;
  const Eigen::Vector2d face(-0.039, 7.799), retract(-0.3906, -0.9205);
  const Eigen::Vector2d block = face + 0.8 * retract;
  auto scene_with_block_at = [&](double x0) {
    risk_test::SceneConfig scene;
    scene.boxes.push_back({{10.75, -0.05, lining_z - 0.14}, {10.85, 0.10, lining_z + 0.02}});
    scene.boxes.push_back({{x0, block.x() - 0.03, block.y() - 0.03}, {x0 + 0.06, block.x() + 0.03, block.y() + 0.03}});
    return risk_test::make_dense_map(scene);
  };
  envelope::EnvelopeConfig cfg = risk_test::demo_envelope();
  cfg.corridor_travel_m = 1.0;
  envelope::SweptEnvelope env(cfg);
  env.set_reported_retraction_mm({0, 0, 500, 0});
  const pipeline::DetectionConfig dc;
  auto bracket_of = [](const pipeline::Detection& d) -> const Obstacle* {
    const Obstacle* best = nullptr;
    for (const auto& o : d.obstacles)
      if (o.chainage_near_m < 10.9 && o.chainage_far_m > 10.7 && (!best || o.points > best->points)) best = &o;
    return best;
  };
  for (const double x0 : {10.77, 12.77}) {
    SCOPED_TRACE(x0);
    const auto map = scene_with_block_at(x0);
    pipeline::DetectionWorkspace ws;
    const auto d = pipeline::detect_obstacles(map, env, {1, 0.0}, 0.0, dc, ws);
    ASSERT_TRUE(d.problem.empty()) << d.problem;
    const Obstacle* bracket = bracket_of(d);
    ASSERT_NE(bracket, nullptr);
    EXPECT_LT(bracket->clearance_m, 0.0);  // intrudes at the working position, as before
    // The block's points as the sweep found them in the corridor, at the arm's pose.
    double block_now = INFINITY, own_now = INFINITY;
    for (const auto& z : ws.corridor)
      if (std::abs(z.s_m - (x0 + 0.03)) < 0.2) block_now = std::min(block_now, env.clearance_now_m(z.y_m, z.z_m));
    for (const auto& z : ws.zone)
      if (z.s_m > 10.7 && z.s_m < 10.9 && z.y_m > -0.06 && z.y_m < 0.11 && z.z_m > lining_z - 0.16) own_now = std::min(own_now, env.clearance_now_m(z.y_m, z.z_m));
    ASSERT_TRUE(std::isfinite(block_now));
    ASSERT_GT(own_now, block_now + 0.05);  // the case is the one meant: the block is the nearer
    if (x0 < 11) {
      EXPECT_DOUBLE_EQ(bracket->clearance_now_m, block_now);
    } else {
      EXPECT_GT(bracket->clearance_now_m, block_now + 0.05);
      EXPECT_NEAR(bracket->clearance_now_m, own_now, 0.03);  // its own (a quantile of its points)
    }
  }
  // At the working position the corridors hold nothing nearer than an obstacle's own points.
  env.set_reported_retraction_mm({0, 0, 0, 0});
  pipeline::DetectionWorkspace ws;
  const auto d = pipeline::detect_obstacles(scene_with_block_at(10.77), env, {1, 0.0}, 0.0, dc, ws);
  const Obstacle* bracket = bracket_of(d);
  ASSERT_NE(bracket, nullptr);
  EXPECT_LT(bracket->clearance_now_m, 0.0);
  EXPECT_NEAR(bracket->clearance_now_m, bracket->clearance_m, 0.01);
}

// The profile a retraction is planned against covers the whole section: a catenary frame's drop tube,
// arm and brace (3000 points; 48 samples left 10 cm gaps) each within a 2 cm cell's diagonal of a
// profile point, the nearest point first, and no two profile points in one cell.
TEST(Profile, CoversEveryPartOfTheSectionWithinACellsDiagonal) {
  std::vector<Eigen::Vector2f> section;
  for (int i = 0; i < 1000; ++i) {
    const float f = static_cast<float>(i) / 999.0f;
    section.emplace_back(1.6f, 7.6f - 1.4f * f);                   // drop tube
    section.emplace_back(1.6f - 2.0f * f, 6.2f);                   // arm across to the track
    section.emplace_back(2.2f - 1.6f * f, 7.5f - 1.3f * f);        // brace
  }
  std::swap(section[0], section[1500]);
  std::vector<Eigen::Vector2f> profile;
  cover_section(section, profile);
  ASSERT_FALSE(profile.empty());
  EXPECT_EQ(profile.front(), section.front());
  EXPECT_LT(profile.size(), 600u);
  double worst = 0;
  for (const auto& p : section) {
    double d = INFINITY;
    for (const auto& q : profile) d = std::min(d, static_cast<double>((p - q).norm()));
    worst = std::max(worst, d);
  }
  EXPECT_LE(worst, kProfileCell_m * std::sqrt(2.0) + 1e-6);
  for (size_t a = 0; a < profile.size(); ++a) {
    for (size_t b = a + 1; b < profile.size(); ++b) {
      const bool same = std::floor(profile[a].x() / kProfileCell_m) == std::floor(profile[b].x() / kProfileCell_m) &&
                        std::floor(profile[a].y() / kProfileCell_m) == std::floor(profile[b].y() / kProfileCell_m);
      ASSERT_FALSE(same) << a << " " << b;
    }
  }
}

}  // namespace
}  // namespace tg::features
