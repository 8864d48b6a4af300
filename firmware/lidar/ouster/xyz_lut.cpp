#include "firmware/lidar/ouster/xyz_lut.hpp"

#include <cmath>
#include <numbers>

namespace tg::lidar::ouster {

XyzLut::XyzLut(const Metadata& meta) : beams_(meta.pixels_per_column) {
  const int columns = meta.columns_per_frame;
  const size_t n = static_cast<size_t>(columns) * static_cast<size_t>(beams_);
  direction_.resize(n);
  offset_m_.resize(n);
  // The beam origin sits beam_to_lidar(0,3) out along the encoder direction and beam_to_lidar(2,3) up;
  // ranges are measured from it, so the return is at origin + (r - n) * direction (Ouster sensor docs,
  // "lidar range to XYZ").
  const double bx = meta.beam_to_lidar(0, 3), bz = meta.beam_to_lidar(2, 3);
  const double origin_distance_mm = bz != 0 ? std::hypot(bx, bz) : bx;
  const Eigen::Matrix3d rot = meta.lidar_to_sensor.topLeftCorner<3, 3>();
  const Eigen::Vector3d trans = meta.lidar_to_sensor.topRightCorner<3, 1>();
  constexpr double kDeg = std::numbers::pi / 180.0;
  for (int c = 0; c < columns; ++c) {
    const double encoder = 2.0 * std::numbers::pi * (1.0 - static_cast<double>(c) / columns);
    for (int b = 0; b < beams_; ++b) {
      const double azimuth = -meta.beam_azimuth_deg[static_cast<size_t>(b)] * kDeg;
      const double altitude = meta.beam_altitude_deg[static_cast<size_t>(b)] * kDeg;
      const Eigen::Vector3d dir(std::cos(encoder + azimuth) * std::cos(altitude),
                                std::sin(encoder + azimuth) * std::cos(altitude), std::sin(altitude));
      const Eigen::Vector3d off(std::cos(encoder) * bx - dir.x() * origin_distance_mm,
                                std::sin(encoder) * bx - dir.y() * origin_distance_mm,
                                bz - dir.z() * origin_distance_mm);
      const size_t i = static_cast<size_t>(c) * static_cast<size_t>(beams_) + static_cast<size_t>(b);
      direction_[i] = (rot * dir).cast<float>();
      offset_m_[i] = ((rot * off + trans) * 0.001).cast<float>();
    }
  }
}

}  // namespace tg::lidar::ouster
