// A non-repetitive scan pattern in the spirit of the Livox Horizon: successive beams never retrace
// earlier ones, so that the covered fraction of the field of view keeps growing with integration
// time instead of repeating each frame. Beam k is the k-th point of the R2 low-discrepancy sequence
// (an additive recurrence on the plastic number, Roberts 2018) over the field of view, uniform per
// solid angle, shifted by a per-head offset so that heads do not scan in lockstep. Additive, so a
// frame of beams costs a few additions each (see fill()).
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace tg::sim {

// One beam's nominal direction and its angles (for perturbing it by noise and divergence).
struct Beam {
  double azimuth_rad, elevation_rad;
  Eigen::Vector3d direction;  // unit, LiDAR frame (x forward, y left, z up)
};

class ScanPattern {
 public:
  ScanPattern(double fov_horizontal_deg, double fov_vertical_deg, uint64_t seed);
  // Unit direction of beam k in the LiDAR frame (x forward, y left, z up).
  Eigen::Vector3d direction(uint64_t k) const;
  Beam beam(uint64_t k) const;
  // Beams first .. first + count - 1, appended to out.
  void fill(uint64_t first, size_t count, std::vector<Beam>& out) const;

 private:
  Beam from_unit(double u, double v) const;
  double half_h_rad_, sin_half_v_;
  double offset_u_, offset_v_;
};

}  // namespace tg::sim
