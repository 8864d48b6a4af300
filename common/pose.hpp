// Rigid transforms as configured (x y z in metres, roll pitch yaw in degrees) and as carried in LCM
// messages (3x4 [R|t] row-major). Rotation order: R = Rz(yaw) * Ry(pitch) * Rx(roll). With z up,
// a negative pitch tilts the x axis upward.
#pragma once

#include <Eigen/Geometry>

#include <array>
#include <cmath>

namespace tg::pose {

inline Eigen::Isometry3d from_xyz_rpy(const Eigen::Vector3d& xyz_m, const Eigen::Vector3d& rpy_deg) {
  const Eigen::Vector3d r = rpy_deg * (M_PI / 180.0);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = (Eigen::AngleAxisd(r.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(r.y(), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(r.x(), Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  t.translation() = xyz_m;
  return t;
}

inline void to_row_major_3x4(const Eigen::Isometry3d& t, double out[12]) {
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out[r * 4 + c] = t.linear()(r, c);
    out[r * 4 + 3] = t.translation()(r);
  }
}

inline Eigen::Isometry3d from_row_major_3x4(const double in[12]) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) t.linear()(r, c) = in[r * 4 + c];
    t.translation()(r) = in[r * 4 + 3];
  }
  return t;
}

// True when the 3x3 part is a rotation (orthonormal, determinant +1) within tol.
inline bool is_rigid(const double in[12], double tol = 1e-3) {
  const Eigen::Isometry3d t = from_row_major_3x4(in);
  if (!t.matrix().allFinite()) return false;
  const Eigen::Matrix3d r = t.linear();
  return (r * r.transpose() - Eigen::Matrix3d::Identity()).norm() < tol && std::abs(r.determinant() - 1.0) < tol;
}

}  // namespace tg::pose
