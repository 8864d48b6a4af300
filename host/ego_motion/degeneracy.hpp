// Degeneracy of a registration problem from the eigen-decomposition of its Gauss-Newton Hessian
// (Zhang, Kaess, Singh, "On degeneracy of optimization-based state estimation problems", ICRA 2016).
// A direction whose eigenvalue is small against the largest is not observed by the scan (the axis
// of a smooth tube); the solver then leaves the prior there instead of following noise.
// Rotations are scaled by a lever arm so that radians and metres compare: a rotation of theta moves
// points lever_m away by lever_m * theta.
#pragma once

#include <Eigen/Core>

#include <cstdint>

namespace tg::ego {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;  // [rotation (rad); translation (m)]

struct DegeneracyConfig {
  double lever_m = 10.0;            // typical distance of the scan's points
  double min_eigen_ratio = 0.01;    // eigenvalue / largest below this: degenerate direction
};

struct Degeneracy {
  Eigen::Matrix<double, 6, 1> eigenvalues = Eigen::Matrix<double, 6, 1>::Zero();  // scaled H, ascending
  Matrix6d eigenvectors = Matrix6d::Identity();  // columns, in scaled coordinates [lever*rad; m]
  int degenerate_count = 0;                      // the first degenerate_count eigenvectors
  // Bit i set: the unit axis i ([rx ry rz tx ty tz]) lies mostly (> 0.5 of its length squared) in
  // the degenerate subspace, e.g. bit 3 for along-track (vehicle x) in a straight tunnel.
  uint8_t degenerate_axes = 0;
  double min_ratio() const { return eigenvalues(5) > 0 ? eigenvalues(0) / eigenvalues(5) : 0.0; }
};

// H: Hessian in the vehicle frame (or any frame whose axes the caller knows), [rotation; translation].
Degeneracy analyse_degeneracy(const Matrix6d& H, const DegeneracyConfig& config);

// The Gauss-Newton step -H^-1 b restricted to the directions d found observed: zero along the
// degenerate ones, so that whatever the solver started from (the prior) is kept there. H and b may
// include prior terms beyond the Hessian d was computed from.
Vector6d observed_step(const Degeneracy& d, const Matrix6d& H, const Vector6d& b, const DegeneracyConfig& config);

}  // namespace tg::ego
