// A non-repetitive scan pattern in the spirit of the Livox Horizon: successive beams never retrace
// earlier ones, so that the covered fraction of the field of view keeps growing with integration
// time instead of repeating each frame. Beam k is the k-th point of a 2-D Halton sequence (bases 2 and
// 3) over the field of view, scrambled by a per-head offset so that heads do not scan in lockstep.
#pragma once

#include <Eigen/Core>

#include <cstdint>

namespace tg::sim {

class ScanPattern {
 public:
  ScanPattern(double fov_horizontal_deg, double fov_vertical_deg, uint64_t seed);
  // Unit direction of beam k in the LiDAR frame (x forward, y left, z up).
  Eigen::Vector3d direction(uint64_t k) const;

 private:
  double half_h_rad_, half_v_rad_;
  double offset_u_, offset_v_;
};

}  // namespace tg::sim
