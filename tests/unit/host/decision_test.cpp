#include "host/decision/decision.hpp"

#include <tg/obstacle.hpp>

#include <gtest/gtest.h>

namespace tg::decision {
namespace {

envelope::EnvelopeConfig envelope_config() {
  envelope::EnvelopeConfig c;
  c.actuators.push_back({"arm", {{0, 0}, {1, 0}, {1, 1}}, {0, -1}});
  c.actuators.push_back({"antenna_1", {{0, 2}, {1, 2}, {1, 3}}, {0, -1}});
  c.margin_m = 0.03;
  c.arm_front_x_m = 0.75;
  c.arm_rear_x_m = -0.75;
  return c;
}

features::Obstacle intrusion(double clearance_m, double distance_ahead_m, double chainage_m) {
  features::Obstacle o;
  o.actuator = 1;
  o.points = 10;
  o.clearance_m = clearance_m;
  o.height_m = 0.06;  // stands 60 mm out of the lining
  o.distance_ahead_m = distance_ahead_m;
  o.chainage_near_m = chainage_m;
  o.chainage_far_m = chainage_m + 0.1;
  return o;
}

TEST(Decision, RetractsByShortfallPlusMarginInWholeSteps) {
  Decision d(DecisionConfig{}, envelope_config());
  std::vector<features::Obstacle> obs{intrusion(-0.023, 12.4, 112.4)};
  const Command c = d.update(obs, {true, 100, 1.389, 1}, 0);
  // 23 mm inside + 30 mm margin = 53 mm -> 60 mm in 10 mm steps.
  EXPECT_EQ(c.retraction_mm[1], 60);
  EXPECT_EQ(c.retraction_mm[0], 0);
  EXPECT_EQ(obs[0].risk_level, +tg::obstacle::RISK_WARNING);
  EXPECT_EQ(c.urgent_index(), 0);
  EXPECT_NE(c.reason.find("antenna_1"), std::string::npos) << c.reason;
}

TEST(Decision, TheAllowanceForTheMeasuredClearanceRetractsFurtherButWarnsTheSame) {
  DecisionConfig cfg;
  cfg.clearance_allowance_m = 0.02;
  Decision d(cfg, envelope_config());
  // 13 mm measured (a thin bolt whose tip its points do not reach): 30 - 13 + 20 = 37 -> 40 mm.
  std::vector<features::Obstacle> obs{intrusion(0.013, 12, 112)};
  EXPECT_EQ(d.update(obs, {true, 100, 1.389, 1}, 0).retraction_mm[1], 40);
  EXPECT_EQ(obs[0].risk_level, +tg::obstacle::RISK_WARNING);
  // Clear of the inflated envelope, the allowance does not make a warning of it.
  Decision d2(cfg, envelope_config());
  obs = {intrusion(0.035, 12, 112)};
  EXPECT_EQ(d2.update(obs, {true, 100, 1.389, 1}, 0).retraction_mm[1], 0);
  EXPECT_EQ(obs[0].risk_level, +tg::obstacle::RISK_NOTICE);
}

TEST(Decision, ClearanceAboveMarginNeedsNoAction) {
  Decision d(DecisionConfig{}, envelope_config());
  std::vector<features::Obstacle> obs{intrusion(0.05, 12, 112)};
  const Command c = d.update(obs, {true, 100, 1.389, 1}, 0);
  EXPECT_EQ(c.retraction_mm[1], 0);
  EXPECT_EQ(c.urgent_index(), 0);  // a notice is reported (Modbus obstacle block), not acted on
  EXPECT_EQ(obs[0].risk_level, +tg::obstacle::RISK_NOTICE);
}

TEST(Decision, HoldsUntilTheArmHasPassedTheObstacle) {
  Decision d(DecisionConfig{}, envelope_config());
  std::vector<features::Obstacle> seen{intrusion(-0.02, 10, 110)};
  d.update(seen, {true, 100, 1.389, 1}, 0);
  std::vector<features::Obstacle> none;
  // Obstacle spans 110 .. 110.1; arm's trailing face is chainage - 0.75.
  EXPECT_EQ(d.update(none, {true, 110.8, 1.389, 1}, 8'000'000'000).retraction_mm[1], 50);
  EXPECT_EQ(d.update(none, {true, 110.9, 1.389, 1}, 8'100'000'000).retraction_mm[1], 0);
}

TEST(Decision, TooCloseToAdjustInTimeIsAnAlarm) {
  Decision d(DecisionConfig{}, envelope_config());
  // 200 mm to retract at 0.1 m/s + 0.3 s = 2.3 s, but the obstacle is 2 m ahead at 5 km/h (1.4 s).
  std::vector<features::Obstacle> obs{intrusion(-0.17, 2.0, 102)};
  const Command c = d.update(obs, {true, 100, 1.389, 1}, 0);
  EXPECT_EQ(obs[0].risk_level, +tg::obstacle::RISK_ALARM);
  EXPECT_EQ(c.risk_level, +tg::obstacle::RISK_ALARM);
}

TEST(Decision, TooFewPointsIsNotAnObstacle) {
  Decision d(DecisionConfig{}, envelope_config());
  auto o = intrusion(-0.05, 10, 110);
  o.points = 2;
  std::vector<features::Obstacle> obs{o};
  EXPECT_EQ(d.update(obs, {true, 100, 1.389, 1}, 0).retraction_mm[1], 0);
}

}  // namespace
}  // namespace tg::decision
