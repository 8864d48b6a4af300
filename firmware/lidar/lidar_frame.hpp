// What every LiDAR driver delivers: one frame of points in the LiDAR's own frame with PTP times.
#pragma once

#include <cstdint>
#include <vector>

namespace tg::lidar {

struct LidarPoint {
  float x_m, y_m, z_m;     // LiDAR frame: x forward (optical axis), y left, z up, metres
  uint8_t reflectivity;    // 0-255
  uint8_t tag;             // tg::lidar_chunk::TAG_*
  int32_t time_offset_ns;  // after LidarFrame::start_ns
};

struct LidarFrame {
  int64_t start_ns = 0;           // PTP time of the first point
  int32_t duration_ns = 100'000'000;
  std::vector<LidarPoint> points;
};

}  // namespace tg::lidar
