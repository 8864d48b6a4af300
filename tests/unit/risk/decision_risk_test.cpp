// The decision beyond the basic cases of tests/unit/host/decision_test.cpp: hysteresis, minimum hold,
// reversal, one decision per direction, and the JSON-lines log.
#include <tg/obstacle.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>
#include <random>

#include "host/decision/decision.hpp"
#include "host/decision/decision_log.hpp"
#include "host/envelope/contour.hpp"

namespace tg::decision {
namespace {

envelope::EnvelopeConfig two_actuators() {
  envelope::EnvelopeConfig c;
  c.actuators.push_back({"arm", {{0, 0}, {1, 0}, {1, 1}}, {0, -1}});
  c.actuators.push_back({"antenna_1", {{0, 2}, {1, 2}, {1, 3}}, {0, -1}});
  c.margin_m = 0.03;
  c.arm_front_x_m = 0.75;
  c.arm_rear_x_m = -0.75;
  return c;
}

features::Obstacle tracked(int32_t id, double clearance_m, double ahead_m, double chainage_m, int direction = 1) {
  features::Obstacle o;
  o.track_id = id;
  o.actuator = 1;
  o.points = 10;
  o.direction = static_cast<int8_t>(direction);
  o.clearance_m = clearance_m;
  o.height_m = 0.06;
  o.distance_ahead_m = ahead_m;
  o.chainage_near_m = chainage_m;
  o.chainage_far_m = chainage_m + 0.1;
  return o;
}

constexpr int64_t kS = 1'000'000'000;

TEST(DecisionRisk, HysteresisKeepsAWarningThroughNoiseAtTheThreshold) {
  Decision d(DecisionConfig{}, two_actuators());
  // Clearance to the inflated envelope: -1 mm, +2 mm, -1 mm, +2 mm ...: one warning throughout.
  for (int k = 0; k < 10; ++k) {
    std::vector<features::Obstacle> obs{tracked(7, k % 2 ? 0.032 : 0.029, 12, 112)};
    d.update(obs, {true, 100, 1.389, 1}, k * kS / 10);
    EXPECT_EQ(obs[0].risk_level, +tg::obstacle::RISK_WARNING) << k;
  }
  // Well clear (beyond the 5 mm hysteresis): back to notice.
  std::vector<features::Obstacle> obs{tracked(7, 0.036, 12, 112)};
  d.update(obs, {true, 100, 1.389, 1}, kS);
  EXPECT_EQ(obs[0].risk_level, +tg::obstacle::RISK_NOTICE);
}

TEST(DecisionRisk, HoldOnlyGrowsAndLastsTheMinimumHold) {
  DecisionConfig cfg;
  cfg.min_hold_s = 2.0;
  Decision d(cfg, two_actuators());
  std::vector<features::Obstacle> obs{tracked(3, -0.01, 10, 110)};
  EXPECT_EQ(d.update(obs, {true, 100, 1.389, 1}, 0).retraction_mm[1], 40);
  obs = {tracked(3, 0.0, 9, 110)};  // seen less deep later: the command does not shrink
  EXPECT_EQ(d.update(obs, {true, 101, 1.389, 1}, kS / 10).retraction_mm[1], 40);
  // The arm has passed it (trailing face beyond 110.1) but 2 s have not gone by since the last sighting.
  std::vector<features::Obstacle> none;
  EXPECT_EQ(d.update(none, {true, 111, 10, 1}, kS).retraction_mm[1], 40);
  EXPECT_EQ(d.update(none, {true, 111, 10, 1}, kS / 10 + 2 * kS).retraction_mm[1], 0);
}

TEST(DecisionRisk, AReversalKeepsTheHoldUntilTheArmHasPassedAgain) {
  Decision d(DecisionConfig{}, two_actuators());
  std::vector<features::Obstacle> obs{tracked(5, -0.02, 10, 110)};
  d.update(obs, {true, 100, 1.389, 1}, 0);
  std::vector<features::Obstacle> none;
  // Half-way past the obstacle the train stops, then reverses: the obstacle is now ahead of end B
  // and within the heads' blind 3 m, so the hold must stay until the arm has left it behind again.
  EXPECT_EQ(d.update(none, {true, 110.3, 0, 0}, 5 * kS).retraction_mm[1], 50);
  EXPECT_EQ(d.update(none, {true, 110.0, 1.389, -1}, 6 * kS).retraction_mm[1], 50);
  EXPECT_EQ(d.update(none, {true, 109.3, 1.389, -1}, 7 * kS).retraction_mm[1], 50);  // front face 110.05 > 110.0
  EXPECT_EQ(d.update(none, {true, 109.2, 1.389, -1}, 8 * kS).retraction_mm[1], 0);   // front face 109.95: passed
}

TEST(DecisionRisk, OneDecisionPerDirection) {
  Decision d(DecisionConfig{}, two_actuators());
  // At standstill both ends are watched: one obstacle ahead of each.
  std::vector<features::Obstacle> obs{tracked(1, 0.05, 8, 108, 1), tracked(2, -0.01, 6, 94, -1)};
  d.update(obs, {true, 100, 0, 0}, 0);  // the notice ahead of end A needs a second sighting
  obs = {tracked(1, 0.05, 8, 108, 1), tracked(2, -0.01, 6, 94, -1)};
  const Command c = d.update(obs, {true, 100, 0, 0}, kS / 10);
  ASSERT_GE(c.urgent[0], 0);
  ASSERT_GE(c.urgent[1], 0);
  EXPECT_EQ(obs[static_cast<size_t>(c.urgent[0])].track_id, 1);
  EXPECT_EQ(obs[static_cast<size_t>(c.urgent[1])].track_id, 2);
  EXPECT_EQ(obs[static_cast<size_t>(c.urgent[1])].risk_level, +tg::obstacle::RISK_WARNING);
  EXPECT_EQ(c.retraction_mm[1], 40);
  EXPECT_EQ(c.leading, 0);
  // Standing still nothing is reached: a warning, never an alarm.
  EXPECT_EQ(c.risk_level, +tg::obstacle::RISK_WARNING);
  EXPECT_TRUE(std::isinf(c.assessments[0].time_to_reach_s));
}

TEST(DecisionRisk, ALowBumpClearOfTheEnvelopeIsNothingToWatch) {
  Decision d(DecisionConfig{}, two_actuators());
  auto bump = tracked(1, 0.07, 8, 108);
  bump.height_m = 0.025;  // what the lining's own noise makes
  std::vector<features::Obstacle> obs{bump, tracked(2, 0.04, 9, 109)};
  d.update(obs, {true, 100, 1.389, 1}, 0);
  obs = {bump, tracked(2, 0.04, 9, 109)};  // seen twice: a notice
  d.update(obs, {true, 100, 1.389, 1}, kS / 10);
  EXPECT_EQ(obs[0].track_id, 2);
  EXPECT_EQ(obs[0].risk_level, +tg::obstacle::RISK_NOTICE);
  EXPECT_EQ(obs[1].risk_level, +tg::obstacle::RISK_NONE);
  // Inside the inflated envelope height does not matter: the lining itself may stand inwards.
  auto lining = tracked(3, 0.01, 8, 108);
  lining.height_m = 0.0;
  obs = {lining};
  EXPECT_EQ(d.update(obs, {true, 100, 1.389, 1}, 0).retraction_mm[1], 20);
  EXPECT_EQ(obs[0].risk_level, +tg::obstacle::RISK_WARNING);
}

TEST(DecisionRisk, ANoticeNeedsASecondSightingAnIntrusionDoesNot) {
  Decision d(DecisionConfig{}, two_actuators());
  // A 40 mm bump clear of the inflated envelope, seen once (a cluster of lining noise): nothing yet.
  std::vector<features::Obstacle> obs{tracked(5, 0.06, 15, 115)};
  obs[0].height_m = 0.04;
  d.update(obs, {true, 100, 1.389, 1}, 0);
  EXPECT_EQ(obs[0].risk_level, +tg::obstacle::RISK_NONE);
  // Seen again (any later cycle, the track coasting between): a notice.
  obs = {tracked(5, 0.06, 14, 115)};
  obs[0].height_m = 0.04;
  d.update(obs, {true, 100.5, 1.389, 1}, 3 * kS / 10);
  EXPECT_EQ(obs[0].risk_level, +tg::obstacle::RISK_NOTICE);
  // Two obstacles of one track in one cycle are one sighting.
  obs = {tracked(6, 0.06, 15, 115), tracked(6, 0.06, 15, 115.2)};
  d.update(obs, {true, 100.5, 1.389, 1}, 4 * kS / 10);
  EXPECT_EQ(obs[0].risk_level, +tg::obstacle::RISK_NONE);
  // An intrusion is acted on at first sight.
  obs = {tracked(7, 0.0, 15, 115)};
  EXPECT_EQ(d.update(obs, {true, 100.5, 1.389, 1}, 5 * kS / 10).retraction_mm[1], 30);
  EXPECT_EQ(obs[0].risk_level, +tg::obstacle::RISK_WARNING);
}

TEST(DecisionRisk, RetractionBeyondTheActuatorsTravelIsAnAlarm) {
  DecisionConfig cfg;
  cfg.max_retraction_mm = 100;
  Decision d(cfg, two_actuators());
  std::vector<features::Obstacle> obs{tracked(1, -0.2, 19, 119)};
  const Command c = d.update(obs, {true, 100, 1.389, 1}, 0);
  EXPECT_EQ(obs[0].risk_level, +tg::obstacle::RISK_ALARM);
  EXPECT_EQ(c.retraction_mm[1], 100);
}

// A mast (actuator 0) at y 0.9 .. 1.1, z 4.5 .. 6 retracting straight down, carrying an antenna at
// y -0.5 .. 0.5, z 7.0 .. 7.2 that also retracts straight down.
envelope::EnvelopeConfig mast_and_antenna() {
  envelope::EnvelopeConfig c;
  c.actuators.push_back({"arm", {{0.9, 4.5}, {1.1, 4.5}, {1.1, 6.0}, {0.9, 6.0}}, {0, -1}});
  c.actuators.push_back({"antenna_1", {{-0.5, 7.0}, {0.5, 7.0}, {0.5, 7.2}, {-0.5, 7.2}}, {0, -1}});
  c.margin_m = 0.03;
  return c;
}

// The same, 1.5 m long along the track (the arm's faces 0.75 m before and behind its origin).
envelope::EnvelopeConfig mast_and_antenna_1500_mm_long() {
  auto env = mast_and_antenna();
  env.arm_front_x_m = 0.75;
  env.arm_rear_x_m = -0.75;
  return env;
}

// The same, retracting sideways: the arm's and the antenna's moves are not along one line.
envelope::EnvelopeConfig swung_mast_and_antenna() {
  auto env = mast_and_antenna();
  env.actuators[0].retract_direction = Eigen::Vector2d(-0.6, -0.8);
  env.actuators[1].retract_direction = Eigen::Vector2d(-0.3, -1.0).normalized();
  return env;
}

TEST(PlanRetraction, SomethingAboveTheAntennaIsClearedByTheAntennaAlone) {
  const std::vector<Eigen::Vector2f> bolt{{0.0f, 7.21f}, {0.01f, 7.215f}, {0.0f, 7.25f}};
  const Plan p = plan_retraction(bolt, mast_and_antenna(), 0.03, 10, 1000);
  ASSERT_TRUE(p.feasible);
  EXPECT_EQ(p.retraction_mm[0], 0);
  EXPECT_EQ(p.retraction_mm[1], 20);  // 10 mm above the face: 20 mm more for the 30 mm margin
}

TEST(PlanRetraction, TheDecisionPlansAgainstTheProfileWithTheAllowance) {
  DecisionConfig cfg;
  cfg.clearance_allowance_m = 0.02;
  Decision d(cfg, mast_and_antenna());
  features::Obstacle o = tracked(5, 0.01, 12, 112);
  o.profile_yz_m = {{0.0f, 7.21f}, {0.01f, 7.215f}, {0.0f, 7.25f}};
  std::vector<features::Obstacle> obs{o};
  const Command c = d.update(obs, {true, 100, 1.389, 1}, 0);
  EXPECT_EQ(obs[0].risk_level, +tg::obstacle::RISK_WARNING);
  EXPECT_EQ(c.retraction_mm[0], 0);
  EXPECT_EQ(c.retraction_mm[1], 40);  // 10 mm above the face: 20 for the margin + 20 for the allowance
}

// The arm and the antenna both retract downwards, so their travels add: a bolt 95 mm into the
// antenna needs 125 mm between them (130 in steps). The least retraction is the antenna's alone; the pose reached
// soonest shares it (about 65 mm each), and one already heading further stays where it heads.
TEST(PlanRetraction, TheQuickestPoseSharesTheTravelAndKeepsWhereTheArmHeads) {
  const auto env = mast_and_antenna();
  const std::vector<Eigen::Vector2f> bolt{{0.0f, 7.105f}, {0.0f, 7.3f}};
  const Plan least = plan_retraction(bolt, env, 0.03, 10, 1000);
  ASSERT_TRUE(least.feasible);
  EXPECT_EQ(least.retraction_mm[0], 0);
  EXPECT_EQ(least.retraction_mm[1], 130);
  const Plan quick = quickest_retraction(bolt, env, 0.03, 10, 1000, {0, 0, 0, 0});
  ASSERT_TRUE(quick.feasible);
  EXPECT_LE(largest_travel_mm(quick.retraction_mm, {0, 0, 0, 0}), 70);
  EXPECT_GE(pose_clearance(bolt, env, quick.retraction_mm), 0.03 - 1e-9);
  const Plan kept = quickest_retraction(bolt, env, 0.03, 10, 1000, {0, 300, 0, 0});
  ASSERT_TRUE(kept.feasible);
  EXPECT_EQ(kept.retraction_mm[0], 0);
  EXPECT_EQ(kept.retraction_mm[1], 300);
}

// 3 m ahead at 2.5 m/s: 1.2 s, 0.9 s after the reaction time; the antenna's 130 mm alone take 1.3 s at
// 0.1 m/s, the shared pose 0.7 s. The decision commands the shared pose, in time: a warning.
TEST(DecisionRisk, APoseOutOfReachInTimeGivesWayToTheQuickest) {
  Decision d(DecisionConfig{}, mast_and_antenna());
  features::Obstacle o = tracked(3, -0.07, 3.0, 103);
  o.profile_yz_m = {{0.0f, 7.105f}, {0.0f, 7.3f}};
  std::vector<features::Obstacle> obs{o};
  const Command c = d.update(obs, {true, 100, 2.5, 1}, 0);
  EXPECT_LE(largest_travel_mm(c.retraction_mm, {0, 0, 0, 0}), 70);
  EXPECT_GE(pose_clearance(o.profile_yz_m, mast_and_antenna(), c.retraction_mm), 0.03 - 1e-9);
  EXPECT_EQ(obs[0].risk_level, +tg::obstacle::RISK_WARNING) << c.reason;
}

// The plan skips the retractions its shortfall rules out; it must find exactly what trying every step
// finds (the first clearing one), on profiles of every kind: above, beside and through the antenna.
TEST(PlanRetraction, SkippingByTheShortfallFindsWhatTryingEveryStepFinds) {
  auto clearance = [](const std::vector<Eigen::Vector2f>& profile, const envelope::Polygon& c, const Eigen::Vector2d& off) {
    double least = INFINITY;
    for (const auto& p : profile) least = std::min(least, envelope::signed_distance(c, p.cast<double>() - off));
    return least;
  };
  // The reference: the arm as plan_retraction moves it, each antenna tried step by step.
  auto reference = [&](const envelope::EnvelopeConfig& env, const std::vector<Eigen::Vector2f>& profile) {
    auto antennas_at = [&](int32_t r0, std::array<int32_t, 4>& r) {
      const Eigen::Vector2d arm_offset = env.actuators[0].retract_direction * (r0 * 1e-3);
      if (clearance(profile, env.actuators[0].contour_m, arm_offset) < 0.03) return false;
      r = {r0, 0, 0, 0};
      int32_t ra = 0;
      while (clearance(profile, env.actuators[1].contour_m, arm_offset + env.actuators[1].retract_direction * (ra * 1e-3)) < 0.03) {
        ra += 10;
        if (ra > 1000) return false;
      }
      r[1] = ra;
      return true;
    };
    std::array<int32_t, 4> r{};
    if (antennas_at(0, r)) return Plan{r, true};
    for (int32_t r0 = 50; r0 <= 1049; r0 += 50) {
      const int32_t hi = std::min<int32_t>(r0, 1000);
      if (!antennas_at(hi, r)) continue;
      std::array<int32_t, 4> best = r;
      for (int32_t f = hi - 10; f > hi - 50 && f > 0; f -= 10) {
        if (!antennas_at(f, r)) break;
        best = r;
      }
      return Plan{best, true};
    }
    return Plan{};
  };
  // Straight down (a tube through the antenna cannot be cleared), and an arm that swings sideways.
  const auto down = mast_and_antenna(), swing = swung_mast_and_antenna();
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> y(-0.8f, 0.8f), z(6.6f, 7.6f), n(3, 30);
  int feasible = 0, moved = 0, by_arm = 0;
  for (int k = 0; k < 400; ++k) {
    std::vector<Eigen::Vector2f> profile;
    const int points = static_cast<int>(n(rng));
    for (int i = 0; i < points; ++i) profile.emplace_back(y(rng), z(rng));
    if (k % 4 < 2) {  // a vertical tube at a random y, alone (either arm)
      profile.clear();
      const float ty = y(rng);
      for (float tz = 5.0f; tz <= 7.6f; tz += 0.05f) profile.emplace_back(ty, tz);
    }
    const auto& env = k % 2 ? swing : down;
    const Plan got = plan_retraction(profile, env, 0.03, 10, 1000), want = reference(env, profile);
    ASSERT_EQ(got.feasible, want.feasible) << k;
    ASSERT_EQ(got.retraction_mm, want.retraction_mm) << k;
    feasible += got.feasible;
    moved += got.feasible && got.retraction_mm[1] > 0;
    by_arm += got.feasible && got.retraction_mm[0] > 0;
  }
  // The draw covers the cases: cleared by the antenna, by the arm, and not at all.
  EXPECT_GT(moved, 30);
  EXPECT_GT(by_arm, 10);
  EXPECT_GT(400 - feasible, 10);
}

// What the decision's plan cache relies on (Decision::plan_for_superset): a plan that keeps the arm at
// its working position, and whose pose also keeps the margin to points added to the profile, is the
// plan of the larger profile. Random profiles, and added points that mostly do and sometimes do not
// keep the margin at that pose.
TEST(PlanRetraction, APlanThatAlsoClearsTheAddedPointsIsTheLargerProfilesPlan) {
  const auto down = mast_and_antenna(), swing = swung_mast_and_antenna();
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> y(-0.7f, 0.7f), z(7.15f, 7.5f), n(1, 25);
  int shared = 0, replanned = 0;
  for (int k = 0; k < 600; ++k) {
    const auto& env = k % 2 ? swing : down;
    std::vector<Eigen::Vector2f> small, added;
    for (int i = static_cast<int>(n(rng)); i > 0; --i) small.emplace_back(y(rng), z(rng));
    for (int i = static_cast<int>(n(rng)); i > 0; --i) added.emplace_back(y(rng), z(rng));
    const Plan p = plan_retraction(small, env, 0.05, 10, 1000);
    if (!p.feasible || p.retraction_mm[0] != 0) continue;
    std::vector<Eigen::Vector2f> large = small;
    large.insert(large.end(), added.begin(), added.end());
    const Plan q = plan_retraction(large, env, 0.05, 10, 1000);
    if (pose_clearance(added, env, p.retraction_mm) >= 0.05) {
      ASSERT_TRUE(q.feasible) << k;
      ASSERT_EQ(q.retraction_mm, p.retraction_mm) << k;
      ++shared;
    } else {
      ++replanned;
    }
  }
  EXPECT_GT(shared, 50);
  EXPECT_GT(replanned, 50);
}

// pose_keeps and path_keeps, the decision's "does this pose (this way) keep the margin?" (boxes first,
// stopping at the first point inside), answer as the full minimum does (pose_clearance,
// path_clearance), for random profiles, poses and margins, both arms.
TEST(PlanRetraction, PoseKeepsAndPathKeepsAreTheFullMinimumAgainstTheMargin) {
  const auto down = mast_and_antenna(), swing = swung_mast_and_antenna();
  std::mt19937 rng(17);
  std::uniform_real_distribution<float> y(-0.8f, 0.8f), z(6.9f, 7.6f), n(1, 40);
  std::uniform_int_distribution<int32_t> mm(0, 60);
  const double margins[] = {-0.02, 0.0, 0.03, 0.08};
  int pose_keeps_n = 0, pose_fails_n = 0, path_keeps_n = 0, path_fails_n = 0;
  for (int k = 0; k < 2000; ++k) {
    const auto& env = k % 2 ? swing : down;
    std::vector<Eigen::Vector2f> profile;
    for (int i = static_cast<int>(n(rng)); i > 0; --i) profile.emplace_back(y(rng), z(rng));
    const std::array<int32_t, 4> from{10 * mm(rng), 10 * mm(rng), 0, 0}, to{10 * mm(rng), 10 * mm(rng), 0, 0};
    const double margin = margins[k % 4];
    const bool pose = pose_clearance(profile, env, from) >= margin;
    ASSERT_EQ(pose_keeps(profile, env, from, margin), pose) << k;
    (pose ? pose_keeps_n : pose_fails_n)++;
    const bool path = path_clearance(profile, env, from, to, 10) >= margin;
    ASSERT_EQ(path_keeps(profile, env, from, to, 10, margin), path) << k;
    (path ? path_keeps_n : path_fails_n)++;
  }
  EXPECT_GT(pose_keeps_n, 200);
  EXPECT_GT(pose_fails_n, 200);
  EXPECT_GT(path_keeps_n, 200);
  EXPECT_GT(path_fails_n, 200);
}

// Patches of a lining stepping in over the antenna (a change of cross-section, seen as many small
// obstacles that share what is remembered): however many share a plan, the command is the plan for
// all of them, and it keeps the margin to every patch.
TEST(DecisionRisk, ManyPatchesThatShareAPlanGetTheRetractionThatClearsThemAll) {
  DecisionConfig cfg;
  cfg.clearance_allowance_m = 0.0;
  const auto env = mast_and_antenna_1500_mm_long();
  Decision d(cfg, env);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> y(-0.45f, 0.45f), dz(0.0f, 0.005f);
  std::vector<features::Obstacle> obs;
  std::vector<Eigen::Vector2f> all;
  for (int k = 0; k < 60; ++k) {
    // 5 to 25 mm above the antenna's top (7.2 m), inside the 30 mm margin: 60 patches from 5 to 17 m ahead.
    auto o = tracked(100 + k, 0.005 + 0.02 * k / 60.0, 5.0 + 0.2 * k, 105.0 + 0.2 * k);
    o.height_m = 0.01;
    for (int i = 0; i < 4; ++i) o.profile_yz_m.emplace_back(y(rng), 7.2f + static_cast<float>(o.clearance_m) + dz(rng));
    all.insert(all.end(), o.profile_yz_m.begin(), o.profile_yz_m.end());
    obs.push_back(o);
  }
  const Command c = d.update(obs, {true, 100, 1.389, 1}, 0);
  const Plan want = plan_retraction(all, env, env.margin_m, cfg.step_mm, cfg.max_retraction_mm);
  ASSERT_TRUE(want.feasible);
  EXPECT_GT(want.retraction_mm[1], 0);
  EXPECT_EQ(c.retraction_mm, want.retraction_mm);
  EXPECT_GE(pose_clearance(all, env, c.retraction_mm), env.margin_m);
  for (const auto& o : obs) EXPECT_EQ(o.risk_level, +tg::obstacle::RISK_WARNING) << o.track_id;
}

// A change of cross-section alongside the arm is remembered from every cycle that saw it: the same
// squares of the cross-section again and again, 200 entries on a generated run. The plans gather
// them one point per square, the nearest: the command is the plan against every point remembered,
// and keeps the margin from each.
TEST(DecisionRisk, ACrossSectionRememberedFromManyCyclesIsClearedAtItsNearestPoints) {
  DecisionConfig cfg;
  cfg.clearance_allowance_m = 0.0;
  const auto env = mast_and_antenna_1500_mm_long();
  Decision d(cfg, env);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> dz(0.0f, 0.012f);
  std::vector<Eigen::Vector2f> all;
  Command c;
  for (int k = 0; k < 20; ++k) {
    // The lining 4-16 mm above the antenna's top over its width, from the zone's near edge on: each
    // cycle's patch reaches nearer than the zone, so every cycle's stays remembered.
    const double chainage = 100.0 + 0.14 * k, front = chainage + env.arm_front_x_m;
    auto o = tracked(1, 0.004, env.zone_near_m - 0.01, front + env.zone_near_m - 0.01);
    o.chainage_far_m = front + 8.0;
    o.height_m = 0.0;
    o.obstacle_class = tg::obstacle::CLASS_CROSS_SECTION_CHANGE;
    for (int i = 0; i < 10; ++i) o.profile_yz_m.emplace_back(-0.45f + 0.1f * static_cast<float>(i), 7.204f + dz(rng));
    all.insert(all.end(), o.profile_yz_m.begin(), o.profile_yz_m.end());
    std::vector<features::Obstacle> obs{o};
    c = d.update(obs, {true, chainage, 1.389, 1}, k * kS / 10);
  }
  const Plan want = plan_retraction(all, env, env.margin_m, cfg.step_mm, cfg.max_retraction_mm);
  ASSERT_TRUE(want.feasible);
  EXPECT_GT(want.retraction_mm[1], 0);
  EXPECT_EQ(c.retraction_mm, want.retraction_mm);
  EXPECT_GE(pose_clearance(all, env, c.retraction_mm), env.margin_m);
}

TEST(PlanRetraction, ATubeThroughTheAntennaNeedsTheArmOrCannotBeCleared) {
  // A vertical tube at y = 0.2 from the vault down to z 5.0: moving the antenna down (1 m at most) does
  // not clear it.
  std::vector<Eigen::Vector2f> tube;
  for (float z = 5.0f; z <= 7.6f; z += 0.05f) tube.emplace_back(0.2f, z);
  auto env = mast_and_antenna();
  EXPECT_FALSE(plan_retraction(tube, env, 0.03, 10, 1000).feasible);
  // With an arm that swings the antennas sideways (retraction towards -y), the arm clears it once the
  // antenna's right end is 30 mm left of the tube: 0.5 - 0.2 + 0.03 = 0.33 m.
  env.actuators[0].retract_direction = {-1, 0};
  const Plan p = plan_retraction(tube, env, 0.03, 10, 1000);
  ASSERT_TRUE(p.feasible);
  EXPECT_EQ(p.retraction_mm[0], 330);
  EXPECT_EQ(p.retraction_mm[1], 0);
  // The decision: a warning with that plan; where nothing clears it, an alarm and everything retracted.
  Decision d(DecisionConfig{}, env);
  features::Obstacle o = tracked(9, -0.1, 15, 115);
  o.profile_yz_m = tube;
  std::vector<features::Obstacle> obs{o};
  const Command c = d.update(obs, {true, 100, 1.389, 1}, 0);
  EXPECT_EQ(obs[0].risk_level, +tg::obstacle::RISK_WARNING);
  EXPECT_EQ(c.retraction_mm[0], 330);
  Decision stuck(DecisionConfig{}, mast_and_antenna());
  obs = {o};
  const Command s = stuck.update(obs, {true, 100, 1.389, 1}, 0);
  EXPECT_EQ(obs[0].risk_level, +tg::obstacle::RISK_ALARM);
  EXPECT_FALSE(s.assessments[0].clearable);
  EXPECT_EQ(s.retraction_mm[0], 1000);
}

// P at 110 m: a rod hanging to 6.9 m at y 0.45 (the antenna alone goes 330 mm down, under it) and a
// box at y -0.7, 6.75 m (0.2 m beside the antenna). Q at 115 m: a tube at y 0.2 through the antenna;
// its plan, P included, swings the antenna 330 mm left, past the rod, and leaves it up. Together the
// antenna goes down and left, onto the box.
struct RodBoxTube {
  envelope::EnvelopeConfig env = mast_and_antenna_1500_mm_long();
  features::Obstacle p = tracked(1, -0.3, 10, 110), q = tracked(2, -0.3, 15, 115);
  std::vector<Eigen::Vector2f> all;  // both profiles
  RodBoxTube() {
    env.actuators[0].retract_direction = {-1, 0};
    for (float z = 6.9f; z <= 7.3f; z += 0.05f) p.profile_yz_m.emplace_back(0.45f, z);
    p.profile_yz_m.emplace_back(-0.7f, 6.75f);
    for (float z = 5.0f; z <= 7.6f; z += 0.05f) q.profile_yz_m.emplace_back(0.2f, z);
    all = p.profile_yz_m;
    all.insert(all.end(), q.profile_yz_m.begin(), q.profile_yz_m.end());
  }
};

// Each obstacle's plan is checked against everything from the arm to the obstacle; the arm holds, per
// actuator, the largest of the plans: for P and Q a pose on the box.
TEST(DecisionRisk, TheCombinedHoldsKeepTheMarginFromEveryHeldObstacle) {
  const RodBoxTube f;
  const auto& env = f.env;
  const auto &p = f.p, &q = f.q;
  const auto& all = f.all;
  const std::vector<features::Obstacle> both{p, q};
  // The case: P's plan and the joint plan differ, and their per-actuator maximum hits the box.
  const Plan p_alone = plan_retraction(p.profile_yz_m, env, 0.03, 10, 1000), joint = plan_retraction(all, env, 0.03, 10, 1000);
  ASSERT_TRUE(p_alone.feasible && joint.feasible);
  EXPECT_EQ(p_alone.retraction_mm[0], 0);
  EXPECT_EQ(p_alone.retraction_mm[1], 330);
  EXPECT_EQ(joint.retraction_mm[0], 330);
  EXPECT_EQ(joint.retraction_mm[1], 0);
  ASSERT_LT(pose_clearance(all, env, {330, 330, 0, 0}), 0.0);

  Decision d(DecisionConfig{}, env);
  for (int k = 0; k <= 20; ++k) {
    // At 1 m/s from 10 m before P to beyond it: each seen while 3 m or more ahead of the arm's
    // face, remembered nearer.
    const double at = 100 + 0.5 * k, front = at + env.arm_front_x_m;
    std::vector<features::Obstacle> obs;
    for (auto o : both) {
      o.distance_ahead_m = o.chainage_near_m - front;
      if (o.distance_ahead_m >= 3) obs.push_back(o);
    }
    const Command c = d.update(obs, {true, at, 1.0, 1}, k * kS / 2);
    EXPECT_GE(pose_clearance(all, env, c.retraction_mm), env.margin_m)
        << "at " << at << ": arm " << c.retraction_mm[0] << " mm, antenna " << c.retraction_mm[1] << " mm";
    if (k == 0) {
      EXPECT_EQ(c.risk_level, +tg::obstacle::RISK_WARNING);
    }
  }
}

// The same P and Q, but Q is reported only in the first cycle (a frame's brace seen once, then missed
// where it lies in the heads' view, so the memory forgets it). Its hold keeps what its plan saw: the
// joint plan for P's and Q's holds must still pull the arm in, not drop it for P's plan alone.
TEST(DecisionRisk, AHoldKeepsWhatItsPlanSawWhenTheObstacleIsMissedLater) {
  const RodBoxTube f;
  const auto& env = f.env;
  const auto &p = f.p, &q = f.q;
  const auto& all = f.all;

  Decision d(DecisionConfig{}, env);
  for (int k = 0; k <= 20; ++k) {
    const double at = 100 + 0.5 * k, front = at + env.arm_front_x_m;
    std::vector<features::Obstacle> obs;
    for (auto o : k == 0 ? std::vector<features::Obstacle>{p, q} : std::vector<features::Obstacle>{p}) {
      o.distance_ahead_m = o.chainage_near_m - front;
      if (o.distance_ahead_m >= 3) obs.push_back(o);
    }
    const Command c = d.update(obs, {true, at, 1.0, 1}, k * kS / 2);
    EXPECT_GE(pose_clearance(all, env, c.retraction_mm), env.margin_m)
        << "at " << at << ": arm " << c.retraction_mm[0] << " mm, antenna " << c.retraction_mm[1] << " mm";
  }
}

// A wire alongside the arm between where the retracted antenna is and where it works: clear of the
// antenna at either pose, but lowering the antenna back sweeps it through the wire. The antenna of
// two_actuators() is a triangle 0.1 m deep at y 0.1 (z 2.0-2.1 at work); retracted 400 mm it is at
// z 1.6-1.7 there, and the wire at (0.1, 1.85) lies 0.15 m from either.
TEST(PlanRetraction, ThePathBetweenTwoClearPosesCanCrossWhatNeitherTouches) {
  const auto env = two_actuators();
  const std::vector<Eigen::Vector2f> wire{{0.1f, 1.85f}};
  EXPECT_GT(pose_clearance(wire, env, {0, 400, 0, 0}), 0.10);
  EXPECT_GT(pose_clearance(wire, env, {0, 0, 0, 0}), 0.10);
  EXPECT_LT(path_clearance(wire, env, {0, 400, 0, 0}, {0, 0, 0, 0}, 10), 0.0);
  EXPECT_NEAR(path_clearance(wire, env, {0, 400, 0, 0}, {0, 600, 0, 0}, 10), pose_clearance(wire, env, {0, 400, 0, 0}), 1e-9);
}

TEST(DecisionRisk, TheArmDoesNotLowerThroughAWireAlongsideItAndLowersOnceItIsPassed) {
  Decision d(DecisionConfig{}, two_actuators());
  // An obstacle at 110 m needs antenna_1 400 mm down; a wire further on (110.5-112 m) lies between
  // the retracted antenna and its working pose.
  std::vector<features::Obstacle> obs{tracked(3, -0.37, 10, 110)};
  features::Obstacle wire = tracked(4, 0.5, 10.5, 110.5);
  wire.chainage_far_m = 112.0;
  wire.profile_yz_m = {{0.1f, 1.85f}};
  const std::vector<features::Obstacle> blockers{wire};
  d.set_reported_retraction_mm({0, 0, 0, 0});
  EXPECT_EQ(d.update(obs, {true, 100, 1.389, 1}, 0, blockers).retraction_mm[1], 400);
  // The obstacle is passed and its hold has lasted; the wire is alongside the arm (110.75-112.25 m).
  std::vector<features::Obstacle> none;
  d.set_reported_retraction_mm({0, 400, 0, 0});
  const Command held = d.update(none, {true, 111.5, 1.389, 1}, 5 * kS);
  EXPECT_EQ(d.active_holds(), 0u);
  EXPECT_EQ(held.retraction_mm[1], 400) << held.reason;
  EXPECT_LT(held.risk_level, +tg::obstacle::RISK_ALARM);
  EXPECT_NE(held.reason.find("lowering waits"), std::string::npos) << held.reason;
  // Past the wire: back to work.
  EXPECT_EQ(d.update(none, {true, 114.0, 1.389, 1}, 7 * kS).retraction_mm[1], 0);
}

TEST(DecisionLogTest, EveryDecisionIsALineWithItsInputs) {
  const std::string path = ::testing::TempDir() + "/decisions.jsonl";
  std::remove(path.c_str());
  Decision d(DecisionConfig{}, two_actuators());
  {
    DecisionLog log(path);
    std::vector<features::Obstacle> none, obs{tracked(4, -0.023, 12.4, 112.4)};
    for (int k = 0; k < 3; ++k) {  // quiet cycles: not a line each, counted in the next one
      const Command quiet = d.update(none, {true, 100, 1.389, 1}, k * kS / 10);
      EXPECT_FALSE(log.write({k * kS / 10, k, "ok", {true, 100, 1.389, 1}, 0, {}, 1000, 0.03, &none, &quiet}));
    }
    const Command c = d.update(obs, {true, 100.4, 1.389, 1}, 3 * kS / 10);
    EXPECT_TRUE(log.write({3 * kS / 10, 3, "ok", {true, 100.4, 1.389, 1}, 0.002, {0, 10, 0, 0}, 1000, 0.03, &obs, &c}));
    EXPECT_EQ(log.lines(), 1);
  }
  std::ifstream in(path);
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  const auto j = nlohmann::json::parse(line);
  EXPECT_EQ(j["quiet_cycles"], 3);
  EXPECT_EQ(j["motion"]["chainage_m"], 100.4);
  EXPECT_EQ(j["reported_retraction_mm"][1], 10);
  EXPECT_EQ(j["curvature_per_m"], 0.002);
  ASSERT_EQ(j["obstacles"].size(), 1u);
  const auto& o = j["obstacles"][0];
  EXPECT_EQ(o["track_id"], 4);
  EXPECT_EQ(o["clearance_mm"], -23);
  EXPECT_EQ(o["inflated_clearance_mm"], -53);
  EXPECT_EQ(o["needed_mm"], 60);
  EXPECT_EQ(o["risk"], +tg::obstacle::RISK_WARNING);
  EXPECT_EQ(j["command"]["retraction_mm"][1], 60);
  EXPECT_EQ(j["holds"].size(), 1u);
  EXPECT_NE(j["command"]["reason"].get<std::string>().find("antenna_1"), std::string::npos);
}

}  // namespace
}  // namespace tg::decision
