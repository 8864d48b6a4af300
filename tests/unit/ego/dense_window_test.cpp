// The densifier: exactly N frames, oldest dropped, points handed out in the current frame with ages,
// bounded memory, and bad input (empty, NaN, out of order) never corrupting the window.
#include "host/densify/dense_window.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace tg::densify {
namespace {

FramePoints frame(int64_t time_ns, double x_m, int points = 100) {
  FramePoints f;
  f.time_ns = time_ns;
  f.world_from_vehicle.translation().x() = x_m;
  for (int i = 0; i < points; ++i) f.xyz_m.emplace_back(10.0, 0.01 * i, 5.0);
  return f;
}

TEST(DenseWindow, HoldsExactlyNFramesAndDropsTheOldest) {
  DenseWindow w({10, 1000});
  for (int k = 0; k < 25; ++k) {
    ASSERT_EQ(w.insert(frame(1000 + k * 100, 0.1 * k)), InsertStatus::kInserted);
    EXPECT_EQ(w.frames(), std::min(k + 1, 10));
  }
  EXPECT_EQ(w.points(), 10u * 100u);
  std::vector<DensePoint> map;
  w.dense_map(frame(1000 + 24 * 100, 2.4).world_from_vehicle, 1000 + 24 * 100, map);
  ASSERT_EQ(map.size(), 1000u);
  // Ages: the newest frame 0, the oldest (frame 15) 9 periods old; nothing older survives.
  int32_t oldest = 0;
  for (const auto& p : map) oldest = std::max(oldest, p.age_ns);
  EXPECT_EQ(oldest, 900);
  EXPECT_EQ(map.front().age_ns, 0);
  EXPECT_EQ(map.front().frame_slot, 0);
}

TEST(DenseWindow, PointsAreMovedIntoTheCurrentVehicleFrame) {
  DenseWindow w({3, 1000});
  w.insert(frame(100, 0.0, 1));   // the point 10 m ahead of a vehicle at x = 0
  w.insert(frame(200, 0.5, 1));   // ... and of one at x = 0.5
  std::vector<DensePoint> map;
  Eigen::Isometry3d now = Eigen::Isometry3d::Identity();
  now.translation().x() = 0.5;
  w.dense_map(now, 200, map);
  ASSERT_EQ(map.size(), 2u);
  EXPECT_NEAR(map[0].xyz_m.x(), 10.0f, 1e-5f);  // newest: as measured
  EXPECT_NEAR(map[1].xyz_m.x(), 9.5f, 1e-5f);   // older: the train has moved 0.5 m towards it
  EXPECT_EQ(map[1].age_ns, 100);
}

TEST(DenseWindow, FarDownTheTrackKeepsMillimetres) {
  DenseWindow w({2, 10});
  w.insert(frame(100, 12'345.678, 1));
  w.insert(frame(200, 12'345.978, 1));
  std::vector<DensePoint> map;
  w.dense_map(frame(200, 12'345.978, 1).world_from_vehicle, 200, map);
  ASSERT_EQ(map.size(), 2u);
  EXPECT_NEAR(map[1].xyz_m.x(), 9.7f, 1e-4f);
}

TEST(DenseWindow, RejectsEmptyAndOutOfOrderFramesWithoutChange) {
  DenseWindow w({10, 1000});
  ASSERT_EQ(w.insert(frame(1000, 0)), InsertStatus::kInserted);
  ASSERT_EQ(w.insert(frame(1100, 0.1)), InsertStatus::kInserted);
  EXPECT_EQ(w.insert(frame(1050, 0.2)), InsertStatus::kOutOfOrder);
  EXPECT_EQ(w.insert(frame(900, 0.2)), InsertStatus::kOutOfOrder);
  EXPECT_EQ(w.insert(frame(1200, 0.2, 0)), InsertStatus::kEmpty);
  FramePoints nan = frame(1300, 0.3, 5);
  for (auto& p : nan.xyz_m) p.x() = std::nan("");
  EXPECT_EQ(w.insert(nan), InsertStatus::kEmpty);
  EXPECT_EQ(w.frames(), 2);
  EXPECT_EQ(w.points(), 200u);
  EXPECT_EQ(w.newest_ns(), 1100);
}

TEST(DenseWindow, AnotherHeadsFrameOfTheSameInstantJoinsItsSlot) {
  DenseWindow w({3, 1000});
  w.insert(frame(100, 0.0, 10));
  w.insert(frame(200, 0.3, 10));
  EXPECT_EQ(w.insert(frame(200, 0.3, 5)), InsertStatus::kJoined);
  EXPECT_EQ(w.frames(), 2);
  EXPECT_EQ(w.points(), 25u);
  w.insert(frame(300, 0.6, 10));
  w.insert(frame(400, 0.9, 10));  // drops the instant 100
  EXPECT_EQ(w.frames(), 3);
  EXPECT_EQ(w.points(), 35u);
}

TEST(DenseWindow, SkipsNonFinitePointsAndCapsFrameSize) {
  DenseWindow w({4, 50});
  FramePoints f = frame(100, 0, 80);
  f.xyz_m[3].y() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(w.insert(f), InsertStatus::kTruncated);
  EXPECT_EQ(w.points(), 50u);
  EXPECT_EQ(w.truncated_points(), 29);
  std::vector<DensePoint> map;
  w.dense_map(f.world_from_vehicle, 100, map);
  for (const auto& p : map) EXPECT_TRUE(p.xyz_m.allFinite());
}

}  // namespace
}  // namespace tg::densify
