// Splits a LiDAR frame into tg::lidar_chunk messages that each fit one UDP datagram. Pure function.
#pragma once

#include <tg/lidar_chunk.hpp>

#include <Eigen/Geometry>

#include <string>
#include <vector>

#include "firmware/lidar/lidar_frame.hpp"

namespace tg::head {

struct FrameIdentity {
  std::string head_id;
  int64_t head_boot_ns = 0;
  int64_t frame_id = 0;
  Eigen::Isometry3d vehicle_from_lidar = Eigen::Isometry3d::Identity();
};

// Chunks of at most max_points points (tg::lidar_chunk::MAX_POINTS by default), as equal in size as
// possible. An empty frame gives one empty chunk so that the host still sees the frame (and the head).
std::vector<tg::lidar_chunk> chunk_frame(const lidar::LidarFrame& frame, const FrameIdentity& id,
                                         int max_points = tg::lidar_chunk::MAX_POINTS);

}  // namespace tg::head
