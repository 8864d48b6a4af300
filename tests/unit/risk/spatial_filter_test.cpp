// The spatial filter on LiDAR-like dense maps: the lining 100 mm from the antennas is not an obstacle,
// what stands out of it is, and the lining itself reaching into the inflated envelope is too.
#include "host/cluster/spatial_filter.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <tg/obstacle.hpp>

#include "host/pipeline/detect.hpp"
#include "tests/unit/risk/synthetic_tunnel.hpp"

namespace tg::cluster {
namespace {

using risk_test::Box;
using risk_test::SceneConfig;

pipeline::Detection run(const SceneConfig& scene, const envelope::EnvelopeConfig& env_cfg, const pipeline::DetectionConfig& cfg = {}) {
  envelope::SweptEnvelope env(env_cfg);
  const auto map = risk_test::make_dense_map(scene);
  pipeline::DetectionWorkspace ws;
  return pipeline::detect_obstacles(map, env, {1, 0.0}, 100.0, cfg, ws);
}

TEST(SpatialFilter, CleanLiningGivesNoObstacle) {
  // Ten different noise draws of a clean tunnel: the lining's range noise reaches into the band, but
  // nothing stands proud of the lining model, so nothing is reported.
  for (uint64_t seed = 1; seed <= 10; ++seed) {
    SceneConfig scene;
    scene.seed = seed;
    const auto d = run(scene, risk_test::demo_envelope());
    EXPECT_GT(d.sweep.watched, 1000) << "the lining near the antennas is seen";
    EXPECT_GT(d.filter.lining_cells, 50);
    EXPECT_EQ(d.obstacles.size(), 0u) << "seed " << seed << ": " << d.filter.proud_points << " proud, "
                                      << d.filter.intrusion_points << " intrusion points";
  }
}

// Heads that all look back from end B see nothing ahead of end A: a train moving with end A leading
// has no view, and an empty zone must not pass for a clear path. The same map with end B leading, or
// at a standstill, is a view.
TEST(Detection, MovingWithNoViewAheadOfTheLeadingEndIsAProblemNotAClearPath) {
  SceneConfig scene;
  scene.heads = {risk_test::Head{{-1.0, 0.6, 4.5}, 20, 180}, risk_test::Head{{-1.0, -0.6, 4.5}, 42, 180}};
  envelope::SweptEnvelope env(risk_test::demo_envelope());
  const auto map = risk_test::make_dense_map(scene);
  pipeline::DetectionWorkspace ws;
  const pipeline::DetectionConfig cfg;
  const auto blind = pipeline::detect_obstacles(map, env, {1, 0.0}, 100.0, cfg, ws);
  EXPECT_LT(blind.sweep.watched, cfg.min_view_points);
  EXPECT_NE(blind.problem.find("no view ahead of end A"), std::string::npos) << blind.problem;
  EXPECT_NE(blind.problem.find("safety.min_view_points"), std::string::npos) << blind.problem;
  EXPECT_TRUE(blind.obstacles.empty());
  const auto seen = pipeline::detect_obstacles(map, env, {-1, 0.0}, 100.0, cfg, ws);
  EXPECT_GT(seen.sweep.watched, 10 * cfg.min_view_points);
  EXPECT_EQ(seen.problem, "");
  EXPECT_EQ(pipeline::detect_obstacles(map, env, {0, 0.0}, 100.0, cfg, ws).problem, "");
  pipeline::DetectionConfig unchecked = cfg;
  unchecked.min_view_points = 0;
  EXPECT_EQ(pipeline::detect_obstacles(map, env, {1, 0.0}, 100.0, unchecked, ws).problem, "");
}

TEST(SpatialFilter, FixedBandAloneWouldRaiseAlarmsOnLiningNoise) {
  // Why the lining model: without it (everything in the band a candidate) the clean tunnel is full
  // of "obstacles".
  SceneConfig scene;
  auto env_cfg = risk_test::demo_envelope();
  envelope::SweptEnvelope env(env_cfg);
  const auto map = risk_test::make_dense_map(scene);
  pipeline::DetectionWorkspace ws;
  pipeline::DetectionConfig cfg;
  cfg.filter.proud_sigmas = 0;
  cfg.filter.min_proud_m = -1;  // every band point passes
  const auto d = pipeline::detect_obstacles(map, env, {1, 0.0}, 100.0, cfg, ws);
  EXPECT_GT(d.obstacles.size(), 0u);
}

TEST(SpatialFilter, BoltStandingOutOfTheLiningIsFoundWithItsClearance) {
  SceneConfig scene;
  // A bracket 30 mm wide, 70 mm out of the lining above antenna 2's outer face (lining at
  // (0.0, 7.891)), 5 m ahead.
  const double lining_z = 7.891, x0 = 5.75;
  scene.boxes.push_back({{x0, -0.015, lining_z - 0.070}, {x0 + 0.03, 0.015, lining_z + 0.02}});
  const auto env_cfg = risk_test::demo_envelope();
  const auto d = run(scene, env_cfg);
  ASSERT_EQ(d.obstacles.size(), 1u) << d.filter.proud_points << " proud points";
  const auto& o = d.obstacles[0];
  envelope::SweptEnvelope env(env_cfg);
  double truth = 1;
  for (double y : {-0.015, 0.015}) truth = std::min(truth, env.classify({x0, y, lining_z - 0.070}, 0).clearance_m);
  EXPECT_EQ(o.actuator, 2);
  EXPECT_NEAR(o.clearance_m, truth, 0.01);  // the requirement: clearance error <= 1 cm
  EXPECT_NEAR(o.distance_ahead_m, x0 - 0.75, 0.05);
  EXPECT_NEAR(o.lateral_m, 0.0, 0.02);
  EXPECT_NEAR(o.chainage_near_m, 100 + x0, 0.05);
}

TEST(SpatialFilter, LiningReachingIntoTheInflatedEnvelopeIsAnIntrusion) {
  // The same tunnel, antenna 2 raised by 80 mm (as if the section narrowed by 80 mm): the lining is
  // 20 mm from it, inside the 30 mm margin, everywhere along the zone.
  auto env_cfg = risk_test::demo_envelope();
  for (auto& v : env_cfg.actuators[2].contour_m) v += Eigen::Vector2d(0.3906, 0.9205) * 0.08;
  SceneConfig scene;
  // Each patch of it as the features describe it (before the patches of one change are one).
  pipeline::DetectionConfig patches;
  patches.features.patch_gap_m = 0;
  const auto d = run(scene, env_cfg, patches);
  ASSERT_GE(d.obstacles.size(), 1u);
  const auto& o = d.obstacles[0];
  EXPECT_EQ(o.actuator, 2);
  EXPECT_NEAR(o.clearance_m, 0.02, 0.015);
  EXPECT_GT(d.filter.intrusion_points, 100);
  // The lining itself: a change of cross-section, with no volume of its own but its box's.
  EXPECT_EQ(o.obstacle_class, tg::obstacle::CLASS_CROSS_SECTION_CHANGE + 0);
  EXPECT_DOUBLE_EQ(o.volume_m3, o.box.volume_m3());
  // As reported: the lining's patches beside antenna 2 are one change along the zone, at the lining's
  // distance within the requirement's 1 cm. Each of its points stands for the lining model there, not
  // for its own range noise: with the points' own distances, the change's clearance lay 1.8 cm on the
  // safe side (the nearest patch: 2.6 cm).
  const auto merged = run(scene, env_cfg);
  int changes = 0;
  for (const auto& m : merged.obstacles) {
    if (m.actuator != 2 || m.obstacle_class != tg::obstacle::CLASS_CROSS_SECTION_CHANGE) continue;
    ++changes;
    EXPECT_NEAR(m.clearance_m, 0.02, 0.01) << "a change of " << m.points << " points";
  }
  EXPECT_GE(changes, 1);
  EXPECT_LE(changes, 3) << "the lining beside antenna 2 reported in pieces";
}

TEST(SpatialFilter, AWireOffAnAntennasInnerFaceIsAnObstacleNotTheLining) {
  // An anchor's wire (10 mm) 20 mm from antenna 1's inner face, which looks away from the lining
  // towards the tunnel's middle, 4 m long, 5-9 m ahead. Nothing else lies near that face, so the
  // wire's points filled its lining cells, became their "lining", stood less than 15 mm out of it, and
  // the wire was reported as the lining itself (a change of cross-section). There is no lining model
  // beside such a face: the wire is a cable all along, 20 mm from the antenna.
  const auto env_cfg = risk_test::demo_envelope();
  const Eigen::Vector2d a(1.086, 6.873), b(1.811, 6.245);  // the inner face (deploy/config/demo/host.yaml)
  const Eigen::Vector2d retract = env_cfg.actuators[1].retract_direction;
  const double radius = 0.005, gap = 0.02;
  const Eigen::Vector2d axis = 0.5 * (a + b) + (gap + radius) * retract;  // the face's outward normal is the retraction's way
  SceneConfig scene;
  const double x0 = 0.75 + 5.0, length = 4.0;
  scene.bars.push_back({{x0, axis.x(), axis.y()}, length, radius});
  envelope::SweptEnvelope env(env_cfg);
  ASSERT_NEAR(env.classify({x0 + 2, axis.x(), axis.y()}, 0).clearance_m, gap + radius, 0.003) << "the wire where it was meant";
  const auto d = run(scene, env_cfg);
  // The heads see it from below, its side away from the antenna (1 cm further than its nearest).
  double near = INFINITY, far = -INFINITY, least = INFINITY;
  for (const auto& o : d.obstacles) {
    EXPECT_NE(o.obstacle_class, tg::obstacle::CLASS_CROSS_SECTION_CHANGE + 0) << o.points << " points " << o.distance_ahead_m << " m ahead";
    if (o.actuator != 1) continue;
    EXPECT_EQ(o.obstacle_class, tg::obstacle::CLASS_CABLE + 0) << o.points << " points " << o.distance_ahead_m << " m ahead";
    near = std::min(near, o.chainage_near_m);
    far = std::max(far, o.chainage_far_m);
    least = std::min(least, o.clearance_m);
  }
  EXPECT_NEAR(least, gap, 0.01);  // the requirement: clearance error <= 1 cm
  EXPECT_GT(far - near, 0.5 * length) << "the wire is seen along much of its length";
}

TEST(SpatialFilter, LiningJustBeyondTheMarginIsNotAnIntrusionWhereverItsNoiseReaches) {
  // Antenna 2 raised by 55 mm (the section narrowed by 55 mm there): the lining is 45-50 mm from it,
  // 15-20 mm beyond the 30 mm margin. Its range noise (1 cm across the lining a few metres ahead, in
  // this map) still carries points inside the inflated envelope; clusters of them were reported at
  // 22-27 mm, 2 cm nearer than the lining is, in every draw: a warning and a retraction for a lining
  // that does not intrude. Nothing beside antenna 2 may be reported inside the margin.
  auto env_cfg = risk_test::demo_envelope();
  for (auto& v : env_cfg.actuators[2].contour_m) v += Eigen::Vector2d(0.3906, 0.9205) * 0.055;
  for (uint64_t seed = 1; seed <= 4; ++seed) {
    SceneConfig scene;
    scene.seed = seed;
    const auto d = run(scene, env_cfg);
    EXPECT_GT(d.filter.lining_cells, 50) << "the lining near the antennas is modelled";
    for (const auto& o : d.obstacles) {
      if (o.actuator != 2) continue;
      EXPECT_GE(o.clearance_m, env_cfg.margin_m) << "seed " << seed << ": " << o.points << " points " << o.distance_ahead_m
                                                 << " m ahead, " << o.height_m << " m out of the lining";
    }
  }
}

TEST(SpatialFilter, TheLiningAtTheZonesEndIsNotCarriedPastItsCellsByAStepInTheNextRow) {
  // At the zone's near edge a cell's neighbourhood has two rows along the track. Beside a catenary
  // frame a plate filled the next row across; a plane through the two rows fits that step exactly,
  // and its slope carried the lining 20-40 mm beyond where it lay, so the lining stood "proud" of
  // its own model: a false detection 3 m ahead. Here the lining lies 70 mm from antenna 2 (inside
  // the band) and a plate 5 mm from it fills the second row (3.5-4.0 m ahead); zone points are made
  // directly, with exact clearances and a little noise.
  const auto env_cfg = risk_test::demo_envelope();
  envelope::SweptEnvelope env(env_cfg);
  const double near = env_cfg.zone_near_m, front = env_cfg.arm_front_x_m;
  const double u0 = 0.3 * env.perimeter_m(2);
  uint64_t state = 12345;
  auto noise_m = [&state] {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>((state >> 33) % 1001) * 1e-5 - 0.005;  // +-5 mm
  };
  auto on_plate = [near](double ahead_m) { return ahead_m >= near + 0.5 && ahead_m < near + 1.0; };
  std::vector<envelope::ZonePoint> zone;
  for (double ahead = near + 0.005; ahead < near + 1.5; ahead += 0.02) {
    for (double u = u0; u < u0 + 0.4; u += 0.01) {
      const double clearance = (on_plate(ahead) ? 0.005 : 0.070) + noise_m();
      zone.push_back({static_cast<uint32_t>(zone.size()), 1, 2, 0, true, static_cast<float>(front + ahead), static_cast<float>(ahead),
                      0.0f, 0.0f, static_cast<float>(clearance), static_cast<float>(u)});
    }
  }
  const FilterConfig cfg;
  const auto r = spatial_filter(zone, env, env_cfg.monitor_band_m, cfg);
  int plate_seeds = 0, lining_seeds = 0;
  for (const auto& c : r.candidates) {
    if (!c.seed) continue;
    const auto& z = zone[c.zone_index];
    (on_plate(z.ahead_m) ? plate_seeds : lining_seeds)++;
    if (z.ahead_m < near + 0.5) {
      EXPECT_LT(c.proud_m, cfg.min_proud_m) << "lining point " << z.ahead_m << " m ahead: its lining model " << c.lining_clearance_m
                                            << " m, the lining itself " << z.clearance_m << " m";
    }
  }
  EXPECT_GT(plate_seeds, 100) << "the plate is inside the inflated envelope";
  EXPECT_EQ(lining_seeds, 0);
}

TEST(SpatialFilter, TheLiningInsideTheMarginStandsForItsModelWhereItIsOnePlainSurface) {
  // The lining 10 mm from antenna 2, inside the 30 mm margin, 5-7 m ahead, with +-5 mm of noise, over
  // four cells across; in the fifth it turns away from the antenna, 10 -> 90 mm across the cell (as
  // beyond an antenna's end). On the plain lining a candidate stands for the lining's model (the
  // features take the model's distance, not the noise's near tail). Where the lining turns within a
  // cell, the cell's median is no surface; its own points follow the turn (the cell's own plane).
  // Beside it the plane through the 3 x 3 cells is tilted by that median (16-29 mm where the lining
  // is at 10 mm): never beyond its own cell's median. Far ahead a cell holds too few points to tell
  // (here two cells of five points, 5.5-6 m ahead): the plane through its neighbours stands for it
  // where each of them is one plain surface, and not beside the turning cell.
  const auto env_cfg = risk_test::demo_envelope();
  envelope::SweptEnvelope env(env_cfg);
  const double front = env_cfg.arm_front_x_m;
  const FilterConfig cfg;
  // On a cell's edge across (the filter divides the perimeter into whole cells of about cell_across_m).
  const double cell_m = env.perimeter_m(2) / std::lround(env.perimeter_m(2) / cfg.cell_across_m);
  const double u0 = std::round(0.3 * env.perimeter_m(2) / cell_m) * cell_m;
  uint64_t state = 777;
  auto noise_m = [&state] {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>((state >> 33) % 1001) * 1e-5 - 0.005;  // +-5 mm
  };
  auto cell_across = [&](double u) { return static_cast<int>(std::floor((u - u0) / cell_m)); };
  auto turning = [&](double u) { return cell_across(u) == 4; };
  auto sparse = [&](double ahead, double u) { return ahead >= 5.5 && ahead < 6.0 && (cell_across(u) == 1 || cell_across(u) == 3); };
  std::vector<envelope::ZonePoint> zone;
  std::vector<double> lining_m;  // where the lining is, without the noise
  int kept_sparse = 0;
  for (int i = 0; i < 100; ++i) {
    const double ahead = 5.01 + 0.02 * i;
    for (int j = 0; u0 + 0.005 + 0.01 * j < u0 + 5 * cell_m; ++j) {
      const double u = u0 + 0.005 + 0.01 * j;
      const double noise = noise_m();
      if (sparse(ahead, u) && (i % 5 != 0 || j % 10 != 5)) continue;  // five points in each
      kept_sparse += sparse(ahead, u);
      const double across = (u - u0 - 4 * cell_m) / cell_m;  // 0 .. 1 in the fifth cell
      lining_m.push_back(turning(u) ? 0.010 + 0.080 * across : 0.010);
      zone.push_back({static_cast<uint32_t>(zone.size()), 1, 2, 0, true, static_cast<float>(front + ahead), static_cast<float>(ahead),
                      0.0f, 0.0f, static_cast<float>(lining_m.back() + noise), static_cast<float>(u)});
    }
  }
  ASSERT_LT(kept_sparse, 2 * cfg.min_cell_points) << "each sparse cell holds fewer points than the model needs";
  const auto r = spatial_filter(zone, env, env_cfg.monitor_band_m, cfg);
  int plain = 0, plain_surface = 0, turned = 0, turned_surface = 0, sparse_plain = 0, sparse_plain_surface = 0, sparse_beside_turn_surface = 0;
  for (const auto& c : r.candidates) {
    if (!c.intrusion) continue;
    const auto& z = zone[c.zone_index];
    const bool lone = sparse(z.ahead_m, z.u_m);
    turned += turning(z.u_m);
    plain += !turning(z.u_m) && !lone;
    sparse_plain += lone && cell_across(z.u_m) == 1;
    if (!c.lining_surface) continue;
    plain_surface += !turning(z.u_m) && !lone;
    turned_surface += turning(z.u_m);
    sparse_plain_surface += lone && cell_across(z.u_m) == 1;
    sparse_beside_turn_surface += lone && cell_across(z.u_m) == 3;
    // At the lining, where it is plain and where it turns.
    const double truth_m = lining_m[c.zone_index];
    EXPECT_NEAR(c.surface_clearance_m, truth_m, 0.005) << z.ahead_m << " m ahead, " << z.u_m - u0 << " m across";
  }
  EXPECT_GT(plain, 1000);
  EXPECT_GT(plain_surface, 0.9 * plain) << "the returns of the plain lining stand for its model";
  EXPECT_GT(turned, 20) << "the turning lining reaches inside the margin at the cell's near side";
  EXPECT_GT(turned_surface, 0.9 * turned) << "the turning cell's own plane follows the turn";
  EXPECT_GE(sparse_plain, 4);
  EXPECT_EQ(sparse_plain_surface, sparse_plain) << "a sparse cell among plain ones stands for their plane";
  EXPECT_EQ(sparse_beside_turn_surface, 0) << "not beside the turn, where the plane is tilted";
}

// Approach-long evidence (densify::kEvidenceSlot: points kept from frames that left the window) adds
// to what the window's own frames seed, never seeds an obstacle itself, and does not place it: kept
// for seconds, it has drifted along the track with the odometry's error.
TEST(Evidence, ConfirmsWhatTheWindowSeesButNeverMakesAnObstacleAloneNorPlacesIt) {
  SceneConfig scene;
  // The bracket of BoltStandingOutOfTheLiningIsFoundWithItsClearance: 30 mm wide, 70 mm out of the
  // lining above antenna 2, 5 m ahead.
  const double lining_z = 7.891, x0 = 5.75;
  scene.boxes.push_back({{x0, -0.015, lining_z - 0.070}, {x0 + 0.03, 0.015, lining_z + 0.02}});
  const auto env_cfg = risk_test::demo_envelope();
  envelope::SweptEnvelope env(env_cfg);
  const auto map = risk_test::make_dense_map(scene);
  // Its returns: at least 35 mm out of the lining (3.5 of its spreads there), across the bracket.
  auto on_bracket = [&](const densify::DensePoint& p) {
    return std::abs(p.xyz_m.y()) < 0.04 && p.xyz_m.z() < lining_z - 0.035 && std::abs(p.xyz_m.x() - x0) < 0.5;
  };
  const pipeline::DetectionConfig cfg;
  pipeline::DetectionWorkspace ws;
  auto detect = [&](const std::vector<densify::DensePoint>& m) { return pipeline::detect_obstacles(m, env, {1, 0.0}, 100.0, cfg, ws); };
  const auto seen = detect(map);
  ASSERT_EQ(seen.obstacles.size(), 1u);
  // Every return of it kept as evidence only, none in the window: nothing to report.
  auto only_evidence = map;
  int bracket_points = 0;
  for (auto& p : only_evidence) {
    if (!on_bracket(p)) continue;
    p.frame_slot = densify::kEvidenceSlot;
    ++bracket_points;
  }
  ASSERT_GE(bracket_points, 10);
  EXPECT_EQ(detect(only_evidence).obstacles.size(), 0u) << bracket_points << " evidence points made an obstacle";
  // The older half of its returns kept as evidence that drifted 50 mm along the track (10 m of
  // odometry at a 0.5 % scale error), and the same returns dropped: one obstacle either way, placed
  // by the window's returns alone, at least as near as the window's returns alone tell.
  auto drifted = map, window_only = map;
  std::erase_if(window_only, [&](const densify::DensePoint& p) { return on_bracket(p) && p.frame_slot >= 5; });
  for (auto& p : drifted) {
    if (!on_bracket(p) || p.frame_slot < 5) continue;
    p.frame_slot = densify::kEvidenceSlot;
    p.xyz_m.x() += 0.05f;
  }
  const auto alone = detect(window_only), with = detect(drifted);
  ASSERT_EQ(alone.obstacles.size(), 1u);
  ASSERT_EQ(with.obstacles.size(), 1u);
  const auto &a = alone.obstacles[0], &w = with.obstacles[0];
  EXPECT_GT(w.points, a.points);
  EXPECT_NEAR(w.chainage_m, a.chainage_m, 1e-6);
  EXPECT_NEAR(w.chainage_near_m, a.chainage_near_m, 1e-6);
  EXPECT_NEAR(w.chainage_far_m, a.chainage_far_m, 1e-6);
  // Across the track only as far as a nearer top moves its centre out of the lining (half the
  // difference, along the lining's normal: nearly vertical here).
  EXPECT_NEAR(w.lateral_m, a.lateral_m, 0.5 * (a.clearance_m - w.clearance_m) + 1e-6);
  EXPECT_NEAR(w.distance_ahead_m, a.distance_ahead_m, 1e-6);
  // How near it comes: evidence never takes an obstacle farther (the nearer of the two, with it and
  // without it), and here its earlier returns of the bracket's top bring it nearer than the window's
  // three returns alone tell (how near the truth is the scenarios' concern: tests/scenario).
  EXPECT_LT(w.clearance_m, a.clearance_m);
}

// A thin object a few metres ahead at 8-12 km/h shows the window two seeds, one short of a cluster
// (a 7.6 mm bolt 68 mm proud was never reported at 12 km/h). Where evidence of it from frames that
// have left the window joins those two, they stand as an obstacle; the two alone, or the evidence
// beside one window seed, do not; nor where they stand out of the lining by less than
// evidence_proud_sigmas of its spread, or lie beyond evidence_within_m.
TEST(Evidence, CorroboratesAWindowClusterOneSeedShort) {
  SceneConfig scene;
  const double lining_z = 7.891, x0 = 5.75;
  scene.boxes.push_back({{x0, -0.015, lining_z - 0.070}, {x0 + 0.03, 0.015, lining_z + 0.02}});
  envelope::SweptEnvelope env(risk_test::demo_envelope());
  const auto map = risk_test::make_dense_map(scene);
  // Its returns at least proud_m out of the lining.
  auto on_bracket = [&](const densify::DensePoint& p, double proud_m) {
    return std::abs(p.xyz_m.y()) < 0.04 && p.xyz_m.z() < lining_z - proud_m && std::abs(p.xyz_m.x() - x0) < 0.5;
  };
  // Those well out of the lining (50 mm: 5 spreads and more).
  std::vector<size_t> window;
  for (size_t i = 0; i < map.size(); ++i)
    if (on_bracket(map[i], 0.050)) window.push_back(i);
  ASSERT_GE(window.size(), 3u);
  const pipeline::DetectionConfig cfg;
  // The clustering's metric: along the track scaled to the link across (20 mm across, 80 mm along).
  const auto along_scale = static_cast<float>(cfg.cluster.tolerance_m / cfg.cluster.along_tolerance_m);
  auto apart = [&](size_t a, size_t b) {
    const Eigen::Vector3f d = map[a].xyz_m - map[b].xyz_m;
    return std::hypot(along_scale * d.x(), std::hypot(d.y(), d.z()));
  };
  // Three of them within one link of each other: two stay in the window, one becomes evidence.
  size_t a = 0, b = 0, e = 0;
  float best = INFINITY;
  for (size_t i : window)
    for (size_t j : window)
      for (size_t k : window) {
        if (i >= j || i == k || j == k) continue;
        const float worst = std::max({apart(i, j), apart(i, k), apart(j, k)});
        if (worst < best) best = worst, a = i, b = j, e = k;
      }
  ASSERT_LT(best, static_cast<float>(cfg.cluster.tolerance_m)) << "no three returns of the bracket within one link";
  // Every return of the bracket 20 mm and more out of the lining (a seed's least) dropped but those kept.
  auto scene_with = [&](bool second, bool evidence) {
    std::vector<densify::DensePoint> m;
    for (size_t i = 0; i < map.size(); ++i) {
      if (on_bracket(map[i], 0.02) && i != a && !(second && i == b) && !(evidence && i == e)) continue;
      m.push_back(map[i]);
      if (i == e) m.back().frame_slot = densify::kEvidenceSlot;
    }
    return m;
  };
  pipeline::DetectionWorkspace ws;
  auto found = [&](const std::vector<densify::DensePoint>& m, const pipeline::DetectionConfig& c) {
    return pipeline::detect_obstacles(m, env, {1, 0.0}, 100.0, c, ws).obstacles.size();
  };
  EXPECT_EQ(found(scene_with(true, true), cfg), 1u) << "two window seeds and their evidence";
  EXPECT_EQ(found(scene_with(true, false), cfg), 0u) << "two window seeds alone";
  EXPECT_EQ(found(scene_with(false, true), cfg), 0u) << "one window seed and its evidence";
  pipeline::DetectionConfig off = cfg, faint = cfg, near = cfg;
  off.cluster.evidence_seeds = 0;
  faint.cluster.evidence_proud_sigmas = 20;
  near.cluster.evidence_within_m = 4.0;  // the bracket is 5 m ahead
  EXPECT_EQ(found(scene_with(true, true), off), 0u) << "corroboration off";
  EXPECT_EQ(found(scene_with(true, true), faint), 0u) << "standing out of the lining by less than 20 of its spreads";
  EXPECT_EQ(found(scene_with(true, true), near), 0u) << "beyond evidence_within_m";
}

}  // namespace
}  // namespace tg::cluster
