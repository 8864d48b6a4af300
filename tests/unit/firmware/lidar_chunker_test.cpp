#include "firmware/head/lidar_chunker.hpp"

#include <gtest/gtest.h>

#include "common/pose.hpp"

namespace tg::head {
namespace {

lidar::LidarFrame frame_of(int n) {
  lidar::LidarFrame f;
  f.start_ns = 1'000'000'000;
  for (int i = 0; i < n; ++i) {
    f.points.push_back({0.001f * static_cast<float>(i), -1.2345f, 7.0f, static_cast<uint8_t>(i % 256), 0, i * 1000});
  }
  return f;
}

TEST(LidarChunker, SplitsIntoBalancedChunksAndKeepsEveryPoint) {
  const auto f = frame_of(24000);
  FrameIdentity id{"F1", 42, 7, pose::from_xyz_rpy({1, 2, 3}, {0, -20, 5})};
  const auto chunks = chunk_frame(f, id);
  ASSERT_EQ(chunks.size(), 8u);  // 24000 / 3000
  int total = 0;
  for (size_t i = 0; i < chunks.size(); ++i) {
    const auto& c = chunks[i];
    EXPECT_EQ(c.chunk_index, static_cast<int>(i));
    EXPECT_EQ(c.chunk_count, 8);
    EXPECT_EQ(c.frame_points, 24000);
    EXPECT_EQ(c.frame_id, 7);
    EXPECT_EQ(c.head_boot_ns, 42);
    EXPECT_LE(c.npoints, tg::lidar_chunk::MAX_POINTS);
    total += c.npoints;
  }
  EXPECT_EQ(total, 24000);
  // Millimetre rounding, per-point time and the extrinsic survive.
  EXPECT_EQ(chunks[0].y_mm[0], -1235);
  EXPECT_EQ(chunks[0].z_mm[0], 7000);
  EXPECT_EQ(chunks[7].time_offset_ns.back(), 23999 * 1000);
  EXPECT_TRUE(pose::from_row_major_3x4(chunks[3].veh_from_lidar).isApprox(id.vehicle_from_lidar, 1e-12));
}

TEST(LidarChunker, UnevenFrameStaysUnderTheLimit) {
  const auto chunks = chunk_frame(frame_of(6001), {"F1", 1, 0, {}});
  ASSERT_EQ(chunks.size(), 3u);
  for (const auto& c : chunks) EXPECT_LE(c.npoints, tg::lidar_chunk::MAX_POINTS);
  EXPECT_EQ(chunks[0].npoints + chunks[1].npoints + chunks[2].npoints, 6001);
}

TEST(LidarChunker, EmptyFrameIsOneEmptyChunk) {
  const auto chunks = chunk_frame(frame_of(0), {"F1", 1, 0, {}});
  ASSERT_EQ(chunks.size(), 1u);
  EXPECT_EQ(chunks[0].npoints, 0);
  EXPECT_EQ(chunks[0].chunk_count, 1);
}

}  // namespace
}  // namespace tg::head
