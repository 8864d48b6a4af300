#include "firmware/sim/sim_lidar.hpp"

#include <cmath>

namespace tg::sim {

SimLidar::SimLidar(const TunnelWorld& world, const SimLidarConfig& config, const Eigen::Isometry3d& vehicle_from_lidar,
                   const ConstantSpeedMotion& motion)
    : world_(world),
      config_(config),
      vehicle_from_lidar_(vehicle_from_lidar),
      motion_(motion),
      pattern_(config.fov_horizontal_deg, config.fov_vertical_deg, config.seed),
      rng_(config.seed) {}

int64_t SimLidar::frame_start_ns(int64_t n) const {
  return motion_.epoch_ns + static_cast<int64_t>(std::llround(static_cast<double>(n) * 1e9 / config_.frame_rate_hz));
}

lidar::LidarFrame SimLidar::frame(int64_t n) {
  lidar::LidarFrame f;
  f.start_ns = frame_start_ns(n);
  f.duration_ns = static_cast<int32_t>(frame_start_ns(n + 1) - f.start_ns);
  const auto per_frame = static_cast<uint64_t>(std::llround(config_.points_per_s / config_.frame_rate_hz));
  f.points.reserve(per_frame);
  std::normal_distribution<double> range_noise(0.0, config_.range_sigma_m);
  const uint64_t first_beam = static_cast<uint64_t>(n) * per_frame;
  for (uint64_t i = 0; i < per_frame; ++i) {
    const auto offset_ns = static_cast<int32_t>(static_cast<double>(i) * f.duration_ns / static_cast<double>(per_frame));
    const Eigen::Isometry3d world_from_lidar = motion_.world_from_vehicle(f.start_ns + offset_ns) * vehicle_from_lidar_;
    const Eigen::Vector3d dir_lidar = pattern_.direction(first_beam + i);
    const Ray ray{world_from_lidar.translation(), world_from_lidar.linear() * dir_lidar};
    const auto hit = world_.cast(ray, config_.max_range_m);
    if (!hit) continue;  // no return: nothing within range
    const double r = hit->range_m + range_noise(rng_);
    const Eigen::Vector3f p = (dir_lidar * r).cast<float>();
    f.points.push_back({p.x(), p.y(), p.z(), hit->reflectivity, 0, offset_ns});
  }
  return f;
}

}  // namespace tg::sim
