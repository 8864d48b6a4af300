#include "firmware/lidar/sim_source.hpp"

#include <algorithm>
#include <thread>

#include "common/clock.hpp"

namespace tg::lidar {

SimSource::SimSource(const sim::TunnelWorld& world, const sim::SimLidarConfig& config,
                     const Eigen::Isometry3d& vehicle_from_lidar, const sim::ConstantSpeedMotion& motion)
    : lidar_(world, config, vehicle_from_lidar, motion), motion_(motion) {
  // Start with the first frame that begins now or later: a head that starts late joins the run.
  const int64_t now = motion.sim_time_ns(clock::now_ns());
  const double period_ns = 1e9 / config.frame_rate_hz;
  next_ = std::max<int64_t>(0, static_cast<int64_t>(std::ceil(static_cast<double>(now - motion.epoch_ns) / period_ns)));
}

std::optional<LidarFrame> SimSource::next_frame(int timeout_ms) {
  const int64_t ready_ns = motion_.wall_time_ns(lidar_.frame_start_ns(next_ + 1));
  const int64_t wait_ns = ready_ns - clock::now_ns();
  if (wait_ns > static_cast<int64_t>(timeout_ms) * clock::kNsPerMs) {
    std::this_thread::sleep_for(std::chrono::milliseconds(timeout_ms));
    return std::nullopt;
  }
  if (wait_ns > 0) std::this_thread::sleep_for(std::chrono::nanoseconds(wait_ns));
  LidarFrame f = lidar_.frame(next_++);
  ++counters_.frames;
  counters_.packets += static_cast<int64_t>(f.points.size());
  return f;
}

}  // namespace tg::lidar
