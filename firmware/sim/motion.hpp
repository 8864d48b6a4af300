// Where the simulated train is at a given PTP time. Every simulated source of one run shares the
// same epoch and profile, so separate head processes agree on the train's position.
#pragma once

#include <Eigen/Geometry>

#include <cstdint>

namespace tg::sim {

struct ConstantSpeedMotion {
  int64_t epoch_ns = 0;            // PTP time at which the train is at start_chainage_m
  double start_chainage_m = 0.0;
  double speed_m_s = 1.389;        // 5 km/h, the default inspection speed
  int direction = 1;               // +1 end A leads (chainage increases), -1 end B leads

  double chainage_at(int64_t t_ns) const {
    return start_chainage_m + direction * speed_m_s * static_cast<double>(t_ns - epoch_ns) * 1e-9;
  }
  // Pose of the vehicle frame in the world (track) frame of a straight alignment.
  Eigen::Isometry3d world_from_vehicle(int64_t t_ns) const {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.translation().x() = chainage_at(t_ns);
    return t;
  }
};

}  // namespace tg::sim
