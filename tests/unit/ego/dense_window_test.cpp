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

namespace tg::densify {
namespace {

// Approach-long evidence: the selected points of the frame about to leave are kept track-fixed, once,
// beyond the window, and dropped by age and by the cap.
TEST(DenseWindow, ApproachEvidenceKeepsSelectedPointsOfLeavingFramesTrackFixed) {
  WindowConfig c{3, 1000};
  c.approach_evidence = true;
  c.evidence_max_age_s = 0.5;
  c.evidence_max_points = 1000;
  DenseWindow w(c);
  std::vector<DensePoint> map;
  const auto pose = [](double x_m) { return frame(0, x_m, 0).world_from_vehicle; };
  for (int k = 0; k < 3; ++k) w.insert(frame(100'000'000LL * k, 0.1 * k, 10));
  // Window full: the oldest frame (k = 0, 10 points, the last ones of the map) is leaving.
  w.dense_map(pose(0.2), 200'000'000, map);
  ASSERT_EQ(map.size(), 30u);
  const auto [first, last] = w.leaving_range();
  ASSERT_EQ(first, 20u);
  ASSERT_EQ(last, 30u);
  const std::vector<uint32_t> keep{21, 25, 3 /* not of the leaving frame: ignored */};
  w.keep_evidence(map, keep, pose(0.2));
  EXPECT_EQ(w.evidence_points(), 2u);
  w.keep_evidence(map, keep, pose(0.2));  // the same leaving frame again: nothing more
  EXPECT_EQ(w.evidence_points(), 2u);
  EXPECT_EQ(w.leaving_range().first, w.leaving_range().second);

  // The next frame drops k = 0 from the window; its two kept points stay where they were on the track.
  w.insert(frame(300'000'000, 0.3, 10));
  w.dense_map(pose(0.3), 300'000'000, map);
  ASSERT_EQ(map.size(), 32u);
  for (size_t i = 30; i < 32; ++i) {
    EXPECT_EQ(map[i].frame_slot, kEvidenceSlot);
    EXPECT_NEAR(map[i].xyz_m.x(), 10.0f - 0.3f, 1e-5f);  // seen 10 m ahead of x = 0, now at x = 0.3
    EXPECT_EQ(map[i].age_ns, 300'000'000);
  }
  // Older than evidence_max_age_s: gone.
  for (int k = 4; k < 10; ++k) w.insert(frame(100'000'000LL * k, 0.1 * k, 10));
  EXPECT_EQ(w.evidence_points(), 0u);
}

TEST(DenseWindow, ApproachEvidenceIsBoundedByItsCap) {
  WindowConfig c{2, 1000};
  c.approach_evidence = true;
  c.evidence_max_age_s = 100;
  c.evidence_max_points = 1000;
  DenseWindow w(c);
  std::vector<DensePoint> map;
  std::vector<uint32_t> all(2000);
  for (uint32_t i = 0; i < all.size(); ++i) all[i] = i;
  for (int k = 0; k < 50; ++k) {
    w.insert(frame(100'000'000LL * k, 0.1 * k, 300));
    w.dense_map(frame(0, 0.1 * k, 0).world_from_vehicle, 100'000'000LL * k, map);
    w.keep_evidence(map, all, frame(0, 0.1 * k, 0).world_from_vehicle);
    EXPECT_LE(w.evidence_points(), 1000u);
  }
  EXPECT_GE(w.evidence_points(), 700u);  // whole batches of 300 are dropped, oldest first
}

}  // namespace
}  // namespace tg::densify
