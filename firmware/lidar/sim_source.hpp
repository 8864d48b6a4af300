// The "sim" LiDAR driver: frames of the simulated tunnel, delivered in real time (a frame becomes
// available when its 100 ms have passed on the PTP clock, scaled by the motion's time_scale), as a
// real sensor would.
#pragma once

#include <memory>

#include "firmware/lidar/lidar_source.hpp"
#include "firmware/sim/sim_lidar.hpp"

namespace tg::lidar {

class SimSource final : public LidarSource {
 public:
  // The world must outlive the source.
  SimSource(const sim::TunnelWorld& world, const sim::SimLidarConfig& config,
            const Eigen::Isometry3d& vehicle_from_lidar, const sim::ConstantSpeedMotion& motion);
  std::optional<LidarFrame> next_frame(int timeout_ms) override;
  SourceCounters counters() const override { return counters_; }
  std::string driver() const override { return "sim"; }
  std::string device() const override { return "virtual tunnel"; }

 private:
  sim::SimLidar lidar_;
  sim::ConstantSpeedMotion motion_;  // for its clock: frames are due on the time-scaled clock
  int64_t next_ = 0;
  SourceCounters counters_;
};

}  // namespace tg::lidar
