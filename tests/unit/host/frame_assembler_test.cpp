#include "host/ingest/frame_assembler.hpp"

#include <gtest/gtest.h>

#include "common/pose.hpp"

namespace tg::ingest {
namespace {

// A frame of `count` chunks of 10 points each; point i of chunk c has x = c*10 + i millimetres.
std::vector<tg::lidar_chunk> make_frame(int64_t frame_id, int count, const std::string& head = "F1", int64_t boot = 100) {
  std::vector<tg::lidar_chunk> chunks;
  for (int c = 0; c < count; ++c) {
    tg::lidar_chunk m{};
    m.frame_start_ns = 1'000'000'000 + frame_id * 100'000'000;
    m.frame_duration_ns = 100'000'000;
    m.head_id = head;
    m.head_boot_ns = boot;
    m.frame_id = frame_id;
    m.chunk_index = static_cast<int16_t>(c);
    m.chunk_count = static_cast<int16_t>(count);
    m.frame_points = count * 10;
    pose::to_row_major_3x4(Eigen::Isometry3d::Identity(), m.veh_from_lidar);
    m.npoints = 10;
    for (int i = 0; i < 10; ++i) {
      m.x_mm.push_back(c * 10 + i);
      m.y_mm.push_back(0);
      m.z_mm.push_back(0);
      m.reflectivity.push_back(1);
      m.tag.push_back(0);
      m.time_offset_ns.push_back(c * 1000 + i);
    }
    chunks.push_back(m);
  }
  return chunks;
}

TEST(FrameAssembler, CompleteFrameIsReleasedWithPointsInChunkOrder) {
  FrameAssembler a;
  auto chunks = make_frame(0, 4);
  std::vector<AssembledFrame> out;
  for (int i : {2, 0, 3, 1}) {  // reordered
    for (auto& f : a.add(chunks[static_cast<size_t>(i)], 0)) out.push_back(std::move(f));
  }
  ASSERT_EQ(out.size(), 1u);
  EXPECT_TRUE(out[0].complete());
  ASSERT_EQ(out[0].points.size(), 40u);
  for (size_t i = 0; i < 40; ++i) EXPECT_FLOAT_EQ(out[0].points[i].xyz_m.x(), static_cast<float>(i) * 1e-3f);
  EXPECT_EQ(a.counters().frames_complete, 1);
}

TEST(FrameAssembler, LostChunkReleasesAnIncompleteFrameAfterTheTimeoutAndCountsIt) {
  AssemblerConfig cfg;
  cfg.timeout_ns = 150'000'000;
  FrameAssembler a(cfg);
  auto chunks = make_frame(0, 4);
  for (int i : {0, 1, 3}) EXPECT_TRUE(a.add(chunks[static_cast<size_t>(i)], 10).empty());
  EXPECT_TRUE(a.flush(100'000'000).empty());
  const auto out = a.flush(160'000'000);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_FALSE(out[0].complete());
  EXPECT_EQ(out[0].chunks_received, 3);
  EXPECT_EQ(out[0].points.size(), 30u);
  EXPECT_EQ(a.counters().frames_incomplete, 1);
  EXPECT_EQ(a.counters().chunks_missing, 1);
  // The missing chunk arriving afterwards is late, not a new frame.
  std::string why;
  EXPECT_TRUE(a.add(chunks[2], 170'000'000, &why).empty());
  EXPECT_EQ(a.counters().chunks_late, 1);
  EXPECT_FALSE(why.empty());
}

TEST(FrameAssembler, NewerFramesPushOutAnIncompleteOne) {
  AssemblerConfig cfg;
  cfg.max_pending_per_head = 2;
  FrameAssembler a(cfg);
  auto f0 = make_frame(0, 2), f1 = make_frame(1, 2), f2 = make_frame(2, 2);
  a.add(f0[0], 0);        // frame 0 misses chunk 1
  a.add(f1[0], 1);
  auto out = a.add(f2[0], 2);  // three pending > 2: frame 0 goes out incomplete
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].frame_id, 0);
  EXPECT_FALSE(out[0].complete());
  out = a.add(f1[1], 3);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].frame_id, 1);
  EXPECT_TRUE(out[0].complete());
}

TEST(FrameAssembler, DuplicateChunkIsIgnoredAndCounted) {
  FrameAssembler a;
  auto chunks = make_frame(0, 3);
  a.add(chunks[0], 0);
  a.add(chunks[0], 0);
  a.add(chunks[1], 0);
  const auto out = a.add(chunks[2], 0);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].points.size(), 30u);
  EXPECT_EQ(a.counters().chunks_duplicate, 1);
}

TEST(FrameAssembler, WrongSizeAndInconsistentChunksAreMalformed) {
  FrameAssembler a;
  auto chunks = make_frame(0, 2);
  std::string why;
  auto too_many = chunks[0];
  too_many.frame_points = 5;  // fewer than this chunk carries
  a.add(too_many, 0, &why);
  EXPECT_NE(why.find("frame_points"), std::string::npos) << why;
  auto bad_index = chunks[1];
  bad_index.chunk_index = 2;
  a.add(bad_index, 0, &why);
  EXPECT_NE(why.find("chunk_index"), std::string::npos) << why;
  a.add(chunks[0], 0);
  auto other_count = chunks[1];
  other_count.chunk_count = 3;  // disagrees with chunk 0
  a.add(other_count, 0, &why);
  EXPECT_NE(why.find("disagrees"), std::string::npos) << why;
  auto not_rigid = chunks[1];
  not_rigid.veh_from_lidar[0] = 2.0;
  a.add(not_rigid, 0, &why);
  EXPECT_NE(why.find("rigid"), std::string::npos) << why;
  EXPECT_EQ(a.counters().chunks_malformed, 4);
  // The good chunk still completes the frame: nothing was lost to the bad ones.
  const auto out = a.add(chunks[1], 0);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_TRUE(out[0].complete());
}

TEST(FrameAssembler, HeadRestartFlushesAndStartsOver) {
  FrameAssembler a;
  auto old = make_frame(57, 2, "F1", 100);
  a.add(old[0], 0);
  auto fresh = make_frame(0, 1, "F1", 200);  // restarted: frame ids begin again
  const auto out = a.add(fresh[0], 1);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].frame_id, 57);
  EXPECT_FALSE(out[0].complete());
  EXPECT_EQ(out[1].frame_id, 0);
  EXPECT_EQ(a.counters().head_restarts, 1);
  // A straggler from before the restart is late.
  EXPECT_TRUE(a.add(old[1], 2).empty());
  EXPECT_EQ(a.counters().chunks_late, 1);
}

TEST(FrameAssembler, HeadsAreIndependent) {
  FrameAssembler a;
  auto f1 = make_frame(0, 2, "F1"), r1 = make_frame(0, 2, "R1");
  a.add(f1[0], 0);
  a.add(r1[0], 0);
  EXPECT_EQ(a.add(r1[1], 0).size(), 1u);
  EXPECT_EQ(a.add(f1[1], 0).size(), 1u);
  EXPECT_EQ(a.counters("F1").frames_complete, 1);
  EXPECT_EQ(a.counters("R1").frames_complete, 1);
}

}  // namespace
}  // namespace tg::ingest
