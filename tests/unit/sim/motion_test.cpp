// The train's motion (speed profile, time scale) and what its odometry reports (scale error, slip,
// quantisation).
#include <gtest/gtest.h>

#include <cmath>

#include "firmware/sim/motion.hpp"
#include "firmware/sim/odometry_model.hpp"

namespace tg::sim {
namespace {

constexpr int64_t kS = 1'000'000'000;

ConstantSpeedMotion accelerate_cruise_stop_reverse() {
  ConstantSpeedMotion m;
  m.epoch_ns = 100 * kS;
  m.start_chainage_m = 1000;
  m.speed_m_s = 0;
  m.set_profile({{2.0, 0.5, 10.0}, {0.0, 1.0, 2.0}, {-1.0, 0.5, 5.0}});
  return m;
}

TEST(Motion, AProfileAcceleratesCruisesStopsAndReverses) {
  const auto m = accelerate_cruise_stop_reverse();
  EXPECT_DOUBLE_EQ(m.chainage_at(m.epoch_ns), 1000.0);
  EXPECT_NEAR(m.velocity_at(m.epoch_ns + 2 * kS), 1.0, 1e-12);        // half way up the 4 s ramp
  EXPECT_NEAR(m.chainage_at(m.epoch_ns + 4 * kS), 1004.0, 1e-9);      // 1/2 a t^2
  EXPECT_NEAR(m.chainage_at(m.epoch_ns + 14 * kS), 1024.0, 1e-9);     // + 10 s at 2 m/s
  EXPECT_NEAR(m.chainage_at(m.epoch_ns + 16 * kS), 1026.0, 1e-9);     // braking 2 s to a stop
  EXPECT_EQ(m.direction_at(m.epoch_ns + 17 * kS), 0);                 // standing 2 s
  EXPECT_EQ(m.direction_at(m.epoch_ns + 20 * kS), -1);                // backing up
  EXPECT_NEAR(m.chainage_at(m.epoch_ns + 30 * kS), 1026.0 - 1.0 - 5.0 - 5.0, 1e-9);  // ramp 1 m, hold 5 m, then on
  EXPECT_NEAR(m.acceleration_at(m.epoch_ns + 1 * kS), 0.5, 1e-12);
  EXPECT_EQ(m.acceleration_at(m.epoch_ns + 40 * kS), 0.0);
}

TEST(Motion, ATrainRestsForGoodOnlyWhenItsProfileEndsAtStandstill) {
  // Reversing on for ever: it never rests, though it stands still 2 s on the way.
  EXPECT_FALSE(accelerate_cruise_stop_reverse().rests_from_ns());
  ConstantSpeedMotion m;
  m.epoch_ns = 100 * kS;
  m.speed_m_s = 0;
  m.set_profile({{2.0, 0.5, 10.0}, {0.0, 1.0, 0.0}});
  ASSERT_TRUE(m.rests_from_ns());
  EXPECT_EQ(*m.rests_from_ns(), m.epoch_ns + 16 * kS);  // 4 s up, 10 s at 2 m/s, 2 s braking
  EXPECT_EQ(m.direction_at(*m.rests_from_ns() + 1000 * kS), 0);
  ConstantSpeedMotion parked;  // a constant speed of zero rests from the start
  parked.epoch_ns = 5 * kS;
  parked.speed_m_s = 0;
  EXPECT_EQ(parked.rests_from_ns(), std::optional<int64_t>(5 * kS));
  parked.speed_m_s = 1.389;
  EXPECT_FALSE(parked.rests_from_ns());
}

TEST(Motion, TimeScaleMapsWallClockToSimulatedTimeBothWays) {
  ConstantSpeedMotion m;
  m.epoch_ns = 1'700'000'000 * kS;
  m.time_scale = 4.0;
  EXPECT_EQ(m.sim_time_ns(m.epoch_ns + kS), m.epoch_ns + 4 * kS);
  EXPECT_EQ(m.wall_time_ns(m.epoch_ns + 4 * kS), m.epoch_ns + kS);
  EXPECT_EQ(m.wall_time_ns(m.sim_time_ns(m.epoch_ns + 123'456'789)), m.epoch_ns + 123'456'789);
}

TEST(OdometryModel, AScaleErrorReadsLongByItsFraction) {
  ConstantSpeedMotion m;
  m.speed_m_s = 2.0;
  OdometryErrors e;
  e.scale_error = 0.01;
  const OdometryModel odo(m, e);
  const auto r = odo.at(50 * kS);
  EXPECT_NEAR(r.chainage_m - m.start_chainage_m, 101.0, 1e-9);
  EXPECT_NEAR(r.speed_m_s, 2.02, 1e-9);
  EXPECT_EQ(r.direction, 1);
}

TEST(OdometryModel, PulsesQuantiseChainageAndSpeed) {
  ConstantSpeedMotion m;
  m.speed_m_s = 1.0;
  OdometryErrors e;
  e.pulses_per_m = 10;
  const OdometryModel odo(m, e);
  const auto r = odo.at(1'234'000'000);
  EXPECT_NEAR(r.chainage_m, 1.2, 1e-12);
  EXPECT_EQ(r.pulse_count, 12);
  EXPECT_NEAR(r.speed_m_s, 1.0, 1e-9);  // 1 pulse in 0.1 s
}

TEST(OdometryModel, WheelsSlipUnderTractionAndBrakingAndCountBackwardsInReverse) {
  const auto m = accelerate_cruise_stop_reverse();
  OdometryErrors e;
  e.slip_fraction = 0.05;
  e.slip_full_at_m_s2 = 0.5;
  e.pulses_per_m = 100;
  const OdometryModel odo(m, e);
  // Accelerating at 0.5 m/s^2 (full slip): 4 m true, the wheel reads 5 % more.
  EXPECT_NEAR(odo.wheel_distance_m(m.epoch_ns + 4 * kS), 4.0 * 1.05, 1e-9);
  // Cruising adds exactly; braking at 1 m/s^2 reads 5 % short over its 2 m.
  EXPECT_NEAR(odo.wheel_distance_m(m.epoch_ns + 16 * kS), 4.2 + 20.0 + 2.0 * 0.95, 1e-9);
  // Reversing: the count goes back down.
  EXPECT_LT(odo.at(m.epoch_ns + 30 * kS).pulse_count, odo.at(m.epoch_ns + 16 * kS).pulse_count);
  EXPECT_EQ(odo.at(m.epoch_ns + 30 * kS).direction, -1);
  EXPECT_EQ(odo.at(m.epoch_ns + 17 * kS).direction, 0);
}

}  // namespace
}  // namespace tg::sim
