// Ground truth and the scorer: static truth of an obstacle against its analytic figures, the
// instant-by-instant truth against the arm envelope, the truth file round trip, and the scorer on a
// scripted run (a detection, a warning, a miss, a false alarm).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <tg/obstacle.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "common/config.hpp"
#include "firmware/sim/obstacle_builders.hpp"
#include "host/tools/eval/scorer.hpp"
#include "host/tools/eval/truth_file.hpp"
#include "tests/support/test_env.hpp"

namespace tg::eval {
namespace {

constexpr double kPi = 3.14159265358979323846;

envelope::EnvelopeConfig demo_envelope() {
  auto host = config::Node::load_file(test::source("deploy/config/demo/host.yaml"));
  auto env = host.map("envelope");
  return envelope::parse_envelope_config(env);
}

sim::Obstacle bolt(int32_t id, double chainage_m, double angle_deg, double diameter_m, double height_m) {
  sim::Obstacle o = sim::make_raised_object(sim::default_double_track_section(), {chainage_m, angle_deg, 0, diameter_m, height_m, true});
  o.id = id;
  return o;
}

TEST(Truth, StaticTruthOfABoltIsItsAnalyticGeometry) {
  const sim::TunnelWorld world(sim::default_double_track_section(), {bolt(1, 30.0, 67.0, 0.01, 0.08)});
  sim::ConstantSpeedMotion m;
  TruthModel model(world, m, demo_envelope());
  const auto near = model.obstacles_near(25, 35);
  ASSERT_EQ(near.size(), 1u);
  const TruthObstacle& t = *near[0];
  EXPECT_NEAR(t.width_m, 0.010, 0.0005);
  EXPECT_NEAR(t.protrusion_m, 0.080, 0.0015);
  EXPECT_NEAR(t.size_m.maxCoeff(), 0.080, 0.0015);
  EXPECT_NEAR(t.volume_m3, kPi * 0.005 * 0.005 * 0.080, 0.03 * kPi * 0.005 * 0.005 * 0.080);
  EXPECT_TRUE(t.compact);
  EXPECT_TRUE(t.in_detection_width);  // 67 deg: under antenna 2
  // The working clearance is that of the bolt's tip to antenna 2's contour.
  const Eigen::Vector2d c = world.section().arcs[0].centre;
  const Eigen::Vector2d tip = c + (6.4 - 0.08) * Eigen::Vector2d(std::cos(67 * kPi / 180), std::sin(67 * kPi / 180));
  envelope::ArmEnvelope env(demo_envelope());
  EXPECT_NEAR(t.clearance_working_m, env.clearance(tip).plain_m, 0.003);
  EXPECT_EQ(t.actuator_working, 2);
  // Outside the antennas' span (120 deg: beyond antenna 3) it is outside the detection width.
  const sim::TunnelWorld w2(sim::default_double_track_section(), {bolt(2, 30.0, 120.0, 0.01, 0.08)});
  TruthModel m2(w2, m, demo_envelope());
  EXPECT_FALSE(m2.obstacles_near(25, 35).front()->in_detection_width);
  EXPECT_NEAR(model.width_arc_m(), 5.0, 0.1);
}

TEST(Truth, SamplesFollowTheTrainAndTheArmPose) {
  const sim::TunnelWorld world(sim::default_double_track_section(), {bolt(1, 30.0, 67.0, 0.01, 0.14)});
  sim::ConstantSpeedMotion m;
  m.epoch_ns = 0;
  m.speed_m_s = 2.0;
  m.start_chainage_m = 0;
  const auto env = demo_envelope();
  TruthModel model(world, m, env);
  // At t = 4 s the train is at 8 m; the bolt (30 m, 5 mm radius) is 30 - 0.005 - 8 - 0.75 ahead.
  const auto s = model.sample(4'000'000'000, {0, 0, 0, 0}, true, 1);
  ASSERT_EQ(s.obstacles.size(), 1u);
  EXPECT_NEAR(s.obstacles[0].distance_ahead_m, 30.0 - 0.005 - 8.0 - env.arm_front_x_m, 0.005);
  EXPECT_FALSE(s.obstacles[0].in_zone);  // 21.2 m: beyond the zone
  const auto at_10 = model.sample(10'000'000'000, {0, 0, 0, 0}, true, 1);  // 20 m: 9.2 m ahead
  ASSERT_EQ(at_10.obstacles.size(), 1u);
  EXPECT_TRUE(at_10.obstacles[0].in_zone);
  const double working = at_10.obstacles[0].clearance_zone_m;
  EXPECT_LT(working, 0.0);  // 140 mm proud: inside antenna 2
  EXPECT_NEAR(at_10.obstacles[0].clearance_zone_now_m, working, 1e-9);
  // With antenna 2 retracted by 100 mm the clearance the arm has now grows by about that much.
  const auto retracted = model.sample(10'000'000'000, {0, 0, 100, 0}, true, 1);
  EXPECT_NEAR(retracted.obstacles[0].clearance_zone_m, working, 1e-9);
  EXPECT_GT(retracted.obstacles[0].clearance_zone_now_m, working + 0.08);
  // Alongside the arm (train at 30 m, t = 15 s) the collision check applies.
  const auto alongside = model.sample(15'000'000'000, {0, 0, 0, 0}, true, 1);
  EXPECT_TRUE(alongside.obstacles[0].at_arm);
  EXPECT_NEAR(alongside.obstacles[0].clearance_arm_m, working, 0.003);
}

TEST(TruthFile, RoundTripsEveryRecord) {
  const sim::TunnelWorld world(sim::default_double_track_section(),
                               {bolt(1, 30.0, 67.0, 0.01, 0.14), [] {
                                  auto t = sim::make_transition(sim::default_double_track_section(), {40.0, 1.0, 3.0, 0.05, 40, 100});
                                  t.id = 2;
                                  return t;
                                }()});
  sim::ConstantSpeedMotion m;
  m.epoch_ns = 100;
  m.speed_m_s = 0;
  m.set_profile({{3.0, 0.5, 10.0}});
  TruthModel model(world, m, demo_envelope());
  TruthHeader h;
  h.scenario = "t";
  h.epoch_ns = m.epoch_ns;
  h.profile = m.profile();
  const std::string path = test::temp_dir("truth_file") + "/truth.jsonl";
  {
    std::ofstream out(path);
    out << header_json(h).dump() << "\n";
    for (const auto* o : model.obstacles_near(0, 100)) out << obstacle_json(*o).dump() << "\n";
    out << sample_json(model.sample(12'000'000'000, {1, 2, 3, 4}, true, 1)).dump() << "\n";
    out << R"({"type":"end","t_ns":5})" << "\n";
  }
  const TruthRecord r = read_truth_file(path);
  EXPECT_TRUE(r.ended);
  ASSERT_EQ(r.obstacles.size(), 2u);
  EXPECT_EQ(r.obstacles.at(2).parts.size(), 4u);  // a ramp, 3 m at full depth in 2 pieces, a ramp
  EXPECT_EQ(r.obstacles.at(2).parts[1].band.depth_end_m, 0.05);
  EXPECT_NEAR(r.obstacles.at(1).protrusion_m, 0.14, 0.0015);
  ASSERT_EQ(r.samples.size(), 1u);
  EXPECT_EQ(r.samples[0].retraction_mm[3], 4);
  EXPECT_NEAR(r.header.motion().chainage_at(m.epoch_ns + 12'000'000'000), m.chainage_at(m.epoch_ns + 12'000'000'000), 1e-9);
  std::ofstream(path, std::ios::app) << "{not json\n";
  EXPECT_THROW(read_truth_file(path), std::runtime_error);
}

TEST(TruthFile, AFullSimTruthMessageFitsOneDatagram) {
  TruthSample s;
  for (int i = 0; i < 300; ++i) {
    ObstacleState o;
    o.id = i;
    o.distance_ahead_m = o.threat_ahead_m = 1.0 * i;
    o.in_zone = true;
    o.clearance_zone_m = -0.1;
    o.actuator = 2;
    s.obstacles.push_back(o);
  }
  const tg::sim_truth m = to_message(s, {});
  EXPECT_EQ(m.nobstacles, tg::sim_truth::MAX_OBSTACLES);
  EXPECT_EQ(m.dropped, 100);
  EXPECT_LT(m.getEncodedSize(), 60000);
}

// A scripted run: the train passes a 140 mm bracket-like bolt; the host reports it with a warning
// from 18 m (and a fragment of it with the wrong class), and once reports a warning where nothing is.
TEST(Scorer, DetectionsWarningsErrorsAndFalseAlarmsOfAScriptedRun) {
  const sim::TunnelWorld world(sim::default_double_track_section(),
                               {bolt(1, 30.0, 67.0, 0.01, 0.14), bolt(2, 32.0, 60.0, 0.008, 0.08)});
  sim::ConstantSpeedMotion m;
  m.epoch_ns = 0;
  m.speed_m_s = 2.0;
  const auto env = demo_envelope();
  TruthModel model(world, m, env);
  TruthRecord r;
  r.header = make_header(model, "scripted", 20);
  SystemRun run;
  for (int64_t t = 0; t <= 16'000'000'000; t += 100'000'000) {
    r.samples.push_back(model.sample(t, {0, 0, 0, 0}, true, 1));
    const auto& s = r.samples.back();
    tg::obstacle_list l{};
    l.timestamp_ns = t;
    for (const auto& o : s.obstacles) {
      if (o.id != 1 || o.distance_ahead_m > 18.0 || o.distance_ahead_m < 3.0) continue;
      tg::obstacle rep{};
      rep.risk_level = tg::obstacle::RISK_WARNING;
      rep.obstacle_class = tg::obstacle::CLASS_RAISED_OBJECT;
      for (int k = 0; k < 3; ++k) rep.centroid_mm[k] = static_cast<int32_t>(std::lround((o.centroid_vehicle_m[k] + (k == 1 ? 0.02 : 0.0)) * 1000));
      rep.clearance_mm = static_cast<int32_t>(std::lround(o.clearance_zone_m * 1000)) - 10;
      rep.size_mm[0] = 140;
      rep.size_mm[1] = rep.size_mm[2] = 10;
      rep.volume_cm3 = static_cast<float>(kPi * 0.25 * 14);
      rep.points = 45;
      l.obstacles.push_back(rep);
      // A fragment of it, with the wrong class: half the reports, a tenth of the points.
      tg::obstacle fragment = rep;
      fragment.obstacle_class = tg::obstacle::CLASS_CABLE;
      fragment.points = 5;
      l.obstacles.push_back(fragment);
    }
    if (t == 5'000'000'000) {  // a warning in the middle of nowhere
      tg::obstacle ghost{};
      ghost.risk_level = tg::obstacle::RISK_WARNING;
      ghost.centroid_mm[0] = 8000;
      ghost.centroid_mm[2] = 7000;
      l.obstacles.push_back(ghost);
    }
    l.nobstacles = static_cast<int32_t>(l.obstacles.size());
    run.lists.push_back(l);
  }
  for (const auto* o : model.obstacles_near(-100, 100)) r.obstacles[o->id] = *o;
  const Score s = score(r, run);
  ASSERT_EQ(s.obstacles.size(), 2u);
  const ObstacleScore& hit = s.obstacles[0].id == 1 ? s.obstacles[0] : s.obstacles[1];
  const ObstacleScore& missed = s.obstacles[0].id == 1 ? s.obstacles[1] : s.obstacles[0];
  EXPECT_TRUE(hit.expected_detection);
  EXPECT_TRUE(hit.expected_warning);
  EXPECT_TRUE(hit.detected);
  EXPECT_TRUE(hit.warned);
  EXPECT_NEAR(hit.first_warning_m, 18.0, 0.25);
  EXPECT_NEAR(hit.warning_delay_s, 1.0, 0.1);  // from 20 m to 18 m at 2 m/s, in 0.1 s cycles
  EXPECT_NEAR(hit.position_error_m, 0.02, 0.001);
  EXPECT_NEAR(hit.clearance_error_m, -0.010, 0.001);
  EXPECT_NEAR(hit.class_accuracy, 0.5, 1e-12);
  EXPECT_NEAR(hit.volume_error, 0.0, 0.05);
  EXPECT_FALSE(missed.detected);
  EXPECT_TRUE(missed.expected_detection);
  EXPECT_EQ(s.false_alarms, 1);
  ASSERT_EQ(s.false_detections.size(), 1u);
  EXPECT_NEAR(s.km, 0.032, 1e-9);
  // The requirement table says so.
  auto row = [&](const std::string& start) {
    for (const auto& x : s.rows)
      if (x.requirement.rfind(start, 0) == 0) return x;
    ADD_FAILURE() << "no row " << start;
    return RequirementRow{};
  };
  EXPECT_EQ(row("raised objects >= 5 mm").pass, "no");
  EXPECT_EQ(row("raised objects >= 5 mm").measured.substr(0, 3), "1/2");
  EXPECT_EQ(row("position error").pass, "yes");
  EXPECT_EQ(row("false alarms").pass, "no");
  EXPECT_EQ(row("obstacle class").measured, "50 % of matched reports carry the true class (90 % of their points)");
}

// A large obstacle crosses the watched band in several places and is reported in parts, each with
// the clearance of its own part: the obstacle's clearance is the least of its reports in a cycle,
// which is what the truth's least clearance is compared with (not every part's).
TEST(Scorer, ClearanceOfAnObstacleReportedInPartsIsTheLeastOfItsParts) {
  const sim::TunnelWorld world(sim::default_double_track_section(), {bolt(1, 30.0, 67.0, 0.01, 0.14)});
  sim::ConstantSpeedMotion m;
  m.epoch_ns = 0;
  m.speed_m_s = 2.0;
  const auto env = demo_envelope();
  TruthModel model(world, m, env);
  TruthRecord r;
  r.header = make_header(model, "scripted", 20);
  SystemRun run;
  for (int64_t t = 0; t <= 12'000'000'000; t += 100'000'000) {
    r.samples.push_back(model.sample(t, {0, 0, 0, 0}, true, 1));
    tg::obstacle_list l{};
    l.timestamp_ns = t;
    for (const auto& o : r.samples.back().obstacles) {
      if (o.distance_ahead_m > 18.0 || o.distance_ahead_m < 3.0) continue;
      for (int part = 0; part < 2; ++part) {  // its nearest part 4 mm off the truth, and a part 200 mm further
        tg::obstacle rep{};
        for (int k = 0; k < 3; ++k) rep.centroid_mm[k] = static_cast<int32_t>(std::lround(o.centroid_vehicle_m[k] * 1000));
        rep.clearance_mm = static_cast<int32_t>(std::lround(o.clearance_zone_m * 1000)) + (part == 0 ? 4 : 200);
        rep.clearance_now_mm = rep.clearance_mm;
        l.obstacles.push_back(rep);
      }
    }
    l.nobstacles = static_cast<int32_t>(l.obstacles.size());
    run.lists.push_back(l);
  }
  for (const auto* o : model.obstacles_near(-100, 100)) r.obstacles[o->id] = *o;
  const Score s = score(r, run);
  ASSERT_EQ(s.obstacles.size(), 1u);
  EXPECT_GT(s.obstacles[0].reports, 100);
  EXPECT_NEAR(s.obstacles[0].clearance_error_m, 0.004, 0.001);
  for (const auto& row : s.rows) {
    if (row.requirement.rfind("avoidance", 0) == 0) {
      EXPECT_EQ(row.pass, "yes") << row.measured;
      EXPECT_NE(row.measured.find("median signed +0.4 cm"), std::string::npos) << row.measured;
    }
  }
}

// An anchor section enters the zone by its wires at running height, 20 m before the anchor that
// intrudes. A train that stops (here: the run ends) or reverses before the anchor comes within 20 m
// owed it no warning; one that runs on until it does must have warned.
TEST(Scorer, AnObstacleIsOwedAWarningOnlyOnceItsIntrudingPartIsWithinTheZone) {
  sim::AnchorSpec spec;
  spec.from_chainage_m = 30;
  spec.length_m = 20;
  sim::Obstacle anchor = sim::make_anchor_section(sim::default_double_track_section(), spec);
  anchor.id = 1;
  const sim::TunnelWorld world(sim::default_double_track_section(), {anchor});
  sim::ConstantSpeedMotion m;
  m.epoch_ns = 0;
  m.speed_m_s = 2.0;
  const auto env = demo_envelope();
  TruthModel model(world, m, env);
  auto score_until = [&](int64_t end_ns, TruthModel& truth, const sim::ConstantSpeedMotion& motion) {
    TruthRecord r;
    r.header = make_header(truth, "scripted", 20);
    SystemRun run;
    for (int64_t t = 0; t <= end_ns; t += 100'000'000) {
      const int dir = motion.direction_at(t) != 0 ? motion.direction_at(t) : 1;
      r.samples.push_back(truth.sample(t, {0, 0, 0, 0}, true, dir));
      tg::obstacle_list l{};
      l.timestamp_ns = t;
      run.lists.push_back(l);
    }
    for (const auto* o : truth.obstacles_near(-100, 100)) r.obstacles[o->id] = *o;
    return score(r, run);
  };
  auto warn_row = [](const Score& s) {
    for (const auto& x : s.rows)
      if (x.requirement.rfind("anchor sections", 0) == 0) return x;
    ADD_FAILURE() << "no warning row";
    return RequirementRow{};
  };
  // 6 s: the train at 12 m, the zone's far edge short of 33 m: the wires are in it, the anchor is not.
  const Score stopped = score_until(6'000'000'000, model, m);
  ASSERT_EQ(stopped.obstacles.size(), 1u);
  EXPECT_LT(stopped.obstacles[0].clearance_working_m, -0.05);  // it does intrude, further on
  EXPECT_FALSE(stopped.obstacles[0].expected_warning);
  EXPECT_EQ(warn_row(stopped).pass, "n/a") << warn_row(stopped).measured;
  // 16 s: the train at 32 m, the anchor well inside the far edge, and nothing reported: a miss.
  const Score ran_on = score_until(16'000'000'000, model, m);
  ASSERT_EQ(ran_on.obstacles.size(), 1u);
  EXPECT_TRUE(ran_on.obstacles[0].expected_warning);
  EXPECT_FALSE(ran_on.obstacles[0].warned);
  EXPECT_EQ(warn_row(ran_on).pass, "no") << warn_row(ran_on).measured;
  // 6 s forward, then 10 s back: the anchor lies behind the train (end B leading), never ahead of it.
  sim::ConstantSpeedMotion back;
  back.epoch_ns = 0;
  back.set_profile({{2.0, 0.0, 6.0}, {-2.0, 0.0, 10.0}});
  TruthModel back_model(world, back, env);
  const Score reversed = score_until(16'000'000'000, back_model, back);
  ASSERT_EQ(reversed.obstacles.size(), 1u);
  EXPECT_FALSE(reversed.obstacles[0].expected_warning);
  EXPECT_EQ(warn_row(reversed).pass, "n/a") << warn_row(reversed).measured;
}

}  // namespace
}  // namespace tg::eval
