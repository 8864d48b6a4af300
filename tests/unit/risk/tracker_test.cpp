// Tracking: stable ids in track-fixed coordinates, 3 s clearance statistics.
#include "host/tracking/tracker.hpp"

#include <gtest/gtest.h>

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
