// The track's horizontal alignment: a straight line or a curve of constant radius, along which the
// tunnel's cross-section is swept. Two kinds of coordinates meet here:
//  - track coordinates (s, y, z): s the chainage along the centre line, y to its left (horizontal,
//    perpendicular to it), z up from rail top. Obstacles, ground truth and odometry live here.
//  - a local Cartesian frame L at a reference chainage s_ref: origin on the centre line at s_ref, x along
//    the tangent there, y left, z up. Rays are straight lines only in a Cartesian frame, so ray casting
//    happens in L; choosing s_ref near the sensor keeps the numbers small. L at s_ref = 0 is the "map"
//    frame: a single Cartesian frame for a whole run (exact relative poses for registration truth).
// On a straight alignment L is the track frame shifted by s_ref. Pure geometry, header only.
#pragma once

#include <Eigen/Geometry>

#include <cmath>

namespace tg::sim {

class Alignment {
 public:
  Alignment() = default;  // straight
  // curvature_per_m = 1 / radius, positive when the track curves to the left (seen travelling towards
  // increasing chainage), negative to the right, 0 straight.
  explicit Alignment(double curvature_per_m) : kappa_(curvature_per_m) {}

  double curvature_per_m() const { return kappa_; }
  bool straight() const { return kappa_ == 0.0; }
  // Signed radius (m); infinite when straight.
  double radius_m() const { return straight() ? INFINITY : 1.0 / kappa_; }

  // Pose, in L(s_ref), of the track frame at chainage s (origin on the centre line, x along the track).
  Eigen::Isometry3d local_from_track_frame(double s_ref, double s) const {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    if (straight()) {
      t.translation().x() = s - s_ref;
      return t;
    }
    const double r = 1.0 / kappa_, phi = (s - s_ref) * kappa_;
    t.linear() = Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    t.translation() = Eigen::Vector3d(r * std::sin(phi), r - r * std::cos(phi), 0.0);
    return t;
  }

  // Track coordinates (s, y, z) of a point given in L(s_ref), and back.
  Eigen::Vector3d track_from_local(double s_ref, const Eigen::Vector3d& p) const {
    if (straight()) return {p.x() + s_ref, p.y(), p.z()};
    const double r = 1.0 / kappa_;
    // Centre of curvature at (0, r); the point is C + (r - y)(sin phi, -cos phi).
    const double vx = p.x(), vy = p.y() - r;
    const double rho = std::copysign(std::sqrt(vx * vx + vy * vy), r);  // = r - y
    const double phi = std::atan2(vx / rho, -vy / rho);
    return {s_ref + phi / kappa_, r - rho, p.z()};
  }
  Eigen::Vector3d local_from_track(double s_ref, const Eigen::Vector3d& track) const {
    if (straight()) return {track.x() - s_ref, track.y(), track.z()};
    const double r = 1.0 / kappa_, phi = (track.x() - s_ref) * kappa_, rho = r - track.y();
    return {rho * std::sin(phi), r - rho * std::cos(phi), track.z()};
  }

  // y_local - y_track of a point of L(s_ref): how far the curve has bent away from the tangent there.
  double lateral_offset_m(const Eigen::Vector3d& p_local) const {
    if (straight()) return 0.0;
    // y_track = r - sign(r) |P - C| with w = r - y: y - y_track = x^2 / (w (sqrt(1 + u) + 1)), u = x^2/w^2,
    // written so that no two large numbers are subtracted. Near the tangent point (every ray of a
    // sensor on a curve of R >= 5000 m) a series without square root or division does: its error is
    // below 1e-9 m there.
    const double x2 = p_local.x() * p_local.x(), q = p_local.y() * kappa_;
    if (std::abs(q) < 0.01 && x2 * kappa_ * kappa_ < 0.0025) {
      const double inv_w = kappa_ * (1.0 + q + q * q + q * q * q);  // 1 / (r - y)
      const double u = x2 * inv_w * inv_w;
      return 0.5 * x2 * inv_w * (1.0 - 0.25 * u + 0.125 * u * u);
    }
    const double w = 1.0 / kappa_ - p_local.y();
    return x2 / (w * (std::sqrt(1.0 + x2 / (w * w)) + 1.0));
  }

 private:
  double kappa_ = 0.0;
};

}  // namespace tg::sim
