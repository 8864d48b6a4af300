// Every message must fit one UDP datagram (LCM 1.3.1 drops a whole fragmented message when one
// fragment is lost): the largest message each type can legally carry stays below the limit.
#include <tg/camera_chunk.hpp>
#include <tg/lidar_chunk.hpp>
#include <tg/obstacle_list.hpp>

#include <gtest/gtest.h>

#include "proto/channels.hpp"

namespace {

// LCM 1.3.1 sends a message unfragmented when channel + payload + header stay below 65499 bytes;
// keep a margin for the header and a long channel name.
constexpr int kDatagramBudget = 65499 - 64 - 32;

TEST(MessageSize, FullLidarChunkFitsOneDatagram) {
  tg::lidar_chunk c{};
  c.head_id = "F1234567";
  c.npoints = tg::lidar_chunk::MAX_POINTS;
  c.x_mm.assign(c.npoints, 0);
  c.y_mm.assign(c.npoints, 0);
  c.z_mm.assign(c.npoints, 0);
  c.reflectivity.assign(c.npoints, 0);
  c.tag.assign(c.npoints, 0);
  c.time_offset_ns.assign(c.npoints, 0);
  EXPECT_LT(c.getEncodedSize() + static_cast<int>(tg::channel::lidar(c.head_id).size()), kDatagramBudget);
  EXPECT_GT(c.getEncodedSize(), 50000) << "chunks much smaller than a datagram waste packets";
}

TEST(MessageSize, FullCameraChunkFitsOneDatagram) {
  tg::camera_chunk c{};
  c.head_id = "F1234567";
  c.nbytes = tg::camera_chunk::MAX_BYTES;
  c.data.assign(c.nbytes, 0);
  EXPECT_LT(c.getEncodedSize() + static_cast<int>(tg::channel::camera(c.head_id).size()), kDatagramBudget);
}

TEST(MessageSize, FullObstacleListFitsOneDatagram) {
  tg::obstacle_list l{};
  l.nobstacles = tg::obstacle_list::MAX_OBSTACLES;
  l.obstacles.resize(static_cast<size_t>(l.nobstacles));
  EXPECT_LT(l.getEncodedSize() + static_cast<int>(tg::channel::kObstacles.size()), kDatagramBudget);
}

}  // namespace
