// A simulated LiDAR: casts its scan pattern into the tunnel world from a head mounted on the moving
// train, with range noise, and returns frames as a real driver would (points in the LiDAR frame,
// per-point time offsets, the train's motion during the frame included).
#pragma once

#include <Eigen/Geometry>

#include <cstdint>
#include <random>

#include "firmware/lidar/lidar_frame.hpp"
#include "firmware/sim/motion.hpp"
#include "firmware/sim/scan_pattern.hpp"
#include "firmware/sim/tunnel_world.hpp"

namespace tg::sim {

struct SimLidarConfig {
  double points_per_s = 240'000;   // Livox Horizon
  double frame_rate_hz = 10;
  double fov_horizontal_deg = 81.7;
  double fov_vertical_deg = 25.1;
  double range_sigma_m = 0.02;
  double max_range_m = 90;
  uint64_t seed = 1;
};

class SimLidar {
 public:
  SimLidar(const TunnelWorld& world, const SimLidarConfig& config, const Eigen::Isometry3d& vehicle_from_lidar,
           const ConstantSpeedMotion& motion);
  // Frame number n of this LiDAR: starts at motion.epoch_ns + n / frame_rate.
  lidar::LidarFrame frame(int64_t n);
  int64_t frame_start_ns(int64_t n) const;

 private:
  const TunnelWorld& world_;
  SimLidarConfig config_;
  Eigen::Isometry3d vehicle_from_lidar_;
  ConstantSpeedMotion motion_;
  ScanPattern pattern_;
  std::mt19937_64 rng_;
};

}  // namespace tg::sim
