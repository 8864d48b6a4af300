// Range to Cartesian for an Ouster sensor, per its beam intrinsics: each pixel's direction and beam
// origin offset, precomputed for every (column, beam), in the sensor frame (lidar_to_sensor applied).
#pragma once

#include <Eigen/Core>

#include <vector>

#include "firmware/lidar/ouster/metadata.hpp"

namespace tg::lidar::ouster {

class XyzLut {
 public:
  explicit XyzLut(const Metadata& meta);
  // Point of a return at range_mm (> 0) of beam in column measurement_id, sensor frame, metres.
  Eigen::Vector3f point_m(int measurement_id, int beam, uint32_t range_mm) const {
    const size_t i = static_cast<size_t>(measurement_id) * static_cast<size_t>(beams_) + static_cast<size_t>(beam);
    return direction_[i] * (static_cast<float>(range_mm) * 0.001f) + offset_m_[i];
  }

 private:
  int beams_;
  std::vector<Eigen::Vector3f> direction_;  // unit vector, sensor frame
  std::vector<Eigen::Vector3f> offset_m_;   // beam origin, sensor frame, metres
};

}  // namespace tg::lidar::ouster
