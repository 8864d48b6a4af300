// Tracking: stable ids in track-fixed coordinates, 3 s clearance statistics.
#include "host/tracking/tracker.hpp"

#include <gtest/gtest.h>
#include <tg/obstacle.hpp>

#include <cmath>

namespace tg::tracking {
namespace {

features::Obstacle seen(double chainage_m, double lateral_m, double clearance_m) {
  features::Obstacle o;
  o.chainage_near_m = chainage_m;
  o.chainage_far_m = chainage_m + 0.02;
  o.lateral_m = lateral_m;
  o.vertical_m = 7.8;
  o.min_m = Eigen::Vector3d(0, lateral_m - 0.01, 7.79);
  o.max_m = Eigen::Vector3d(0.02, lateral_m + 0.01, 7.81);
  o.clearance_m = clearance_m;
  return o;
}

TEST(Tracker, SameObstacleKeepsItsIdAsTheTrainMoves) {
  Tracker t;
  std::vector<int32_t> ids_a, ids_b;
  for (int k = 0; k < 40; ++k) {
    // Two bolts 0.5 m apart across the track, seen every 100 ms (their chainage does not move, the
    // measurement jitters by a centimetre).
    std::vector<features::Obstacle> obs{seen(110 + 0.01 * std::sin(k), 0.0, 0.045), seen(110.0, 0.5, 0.06)};
    t.update(obs, k * 100'000'000LL);
    ids_a.push_back(obs[0].track_id);
    ids_b.push_back(obs[1].track_id);
  }
  for (auto id : ids_a) EXPECT_EQ(id, ids_a.front());
  for (auto id : ids_b) EXPECT_EQ(id, ids_b.front());
  EXPECT_NE(ids_a.front(), ids_b.front());
  EXPECT_GE(ids_a.front(), 1);
}

TEST(Tracker, ClearanceMeanAndStdOverTheLastThreeSeconds) {
  Tracker t;
  features::Obstacle last;
  auto clearance = [](int k) { return k < 19 ? 0.20 : (k % 2 ? 0.05 : 0.03); };
  for (int k = 0; k < 50; ++k) {  // 4.9 s at 10 Hz: what is older than 3 s (k < 19) drops out
    std::vector<features::Obstacle> obs{seen(110, 0, clearance(k))};
    t.update(obs, k * 100'000'000LL);
    last = obs[0];
  }
  double sum = 0, sum2 = 0;
  for (int k = 19; k < 50; ++k) {
    sum += clearance(k);
    sum2 += clearance(k) * clearance(k);
  }
  const double mean = sum / 31, sd = std::sqrt((sum2 - sum * sum / 31) / 30);
  EXPECT_NEAR(last.clearance_mean_m, mean, 1e-9);
  EXPECT_NEAR(last.clearance_std_m, sd, 1e-9);
  EXPECT_NEAR(last.clearance_mean_m, 0.0403, 1e-4);
}

// The deepest part of a thin or round object is sampled in one cycle and missed in the next: the
// reported clearance is the least of the last clearance_hold_s (0.5 s), the statistics are the cycles'.
TEST(Tracker, ClearanceIsTheLeastOfTheHoldAndTheStatisticsAreTheCyclesOwn) {
  Tracker t;
  std::vector<double> reported;
  features::Obstacle last;
  auto clearance = [](int k) { return k == 3 ? -0.040 : -0.010; };  // the deep tip seen in cycle 3 only
  for (int k = 0; k < 12; ++k) {
    std::vector<features::Obstacle> obs{seen(110, 0, clearance(k))};
    t.update(obs, k * 100'000'000LL);
    reported.push_back(obs[0].clearance_m);
    last = obs[0];
  }
  for (int k = 0; k < 3; ++k) EXPECT_DOUBLE_EQ(reported[k], -0.010) << k;
  for (int k = 3; k <= 8; ++k) EXPECT_DOUBLE_EQ(reported[k], -0.040) << k;  // 0.5 s after cycle 3 included
  for (int k = 9; k < 12; ++k) EXPECT_DOUBLE_EQ(reported[k], -0.010) << k;
  EXPECT_NEAR(last.clearance_mean_m, (11 * -0.010 - 0.040) / 12, 1e-12);

  // With no hold the cycle's own clearance is reported; another obstacle's track does not lower it.
  Tracker plain(TrackerConfig{0.15, 3.0, 1.0, 0.0});
  for (int k = 0; k < 5; ++k) {
    std::vector<features::Obstacle> obs{seen(110, 0, clearance(k)), seen(110, 0.5, -0.080)};
    plain.update(obs, k * 100'000'000LL);
    EXPECT_DOUBLE_EQ(obs[0].clearance_m, clearance(k)) << k;
    EXPECT_DOUBLE_EQ(obs[1].clearance_m, -0.080) << k;
  }
  // A cable's and a lining patch's least clearance is sampled in every cycle: not held.
  for (const int8_t cls : {tg::obstacle::CLASS_CABLE, tg::obstacle::CLASS_CROSS_SECTION_CHANGE}) {
    Tracker t2;
    for (int k = 0; k < 6; ++k) {
      std::vector<features::Obstacle> obs{seen(110, 0, clearance(k))};
      obs[0].obstacle_class = cls;
      t2.update(obs, k * 100'000'000LL);
      EXPECT_DOUBLE_EQ(obs[0].clearance_m, clearance(k)) << int(cls) << " " << k;
    }
  }
  // The held clearance of one track is not another's either.
  Tracker held;
  for (int k = 0; k < 5; ++k) {
    std::vector<features::Obstacle> obs{seen(110, 0, -0.010), seen(110, 0.5, k == 0 ? -0.080 : 0.020)};
    held.update(obs, k * 100'000'000LL);
    EXPECT_DOUBLE_EQ(obs[0].clearance_m, -0.010) << k;
    EXPECT_DOUBLE_EQ(obs[1].clearance_m, -0.080) << k;
  }
}

TEST(Tracker, TrackEndsWhenUnseenAndANewIdFollows) {
  Tracker t;
  std::vector<features::Obstacle> obs{seen(110, 0, 0.05)};
  t.update(obs, 0);
  const int32_t first = obs[0].track_id;
  std::vector<features::Obstacle> none;
  t.update(none, 2'000'000'000);
  EXPECT_EQ(t.tracks(), 0u);
  obs = {seen(110, 0, 0.05)};
  t.update(obs, 2'100'000'000);
  EXPECT_NE(obs[0].track_id, first);
}

}  // namespace
}  // namespace tg::tracking
