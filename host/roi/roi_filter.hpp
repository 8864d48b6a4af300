// ROI filter: drops what is not the tunnel ahead: points beyond range, outside the kept box, inside the
// car body or the arm (exclusion boxes), and points the sensor tagged as noise. Vehicle frame. Pure.
#pragma once

#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace tg::config {
class Node;
}

namespace tg::roi {

struct Box {
  std::string name;
  Eigen::Vector3f min_m, max_m;
  bool contains(const Eigen::Vector3f& p) const {
    return (p.array() >= min_m.array()).all() && (p.array() <= max_m.array()).all();
  }
};

struct RoiConfig {
  float max_range_m = 40.0f;                // from the LiDAR
  float min_range_m = 0.5f;                 // returns closer than this are the sensor's own window or housing
  Box keep{"keep", {-30, -8, -1}, {30, 8, 10}};
  std::vector<Box> exclude;                 // car body, arm
  bool drop_noise_tag = true;
};

RoiConfig parse_roi_config(config::Node& node);

struct RoiCounters {
  int64_t kept = 0, out_of_range = 0, outside_box = 0, excluded = 0, noise = 0, not_finite = 0;
};

// Keeps the point? p_lidar / p_vehicle are the same point in both frames.
bool keep_point(const RoiConfig& c, const Eigen::Vector3f& p_lidar, const Eigen::Vector3f& p_vehicle, uint8_t tag,
                RoiCounters& counters);

}  // namespace tg::roi
