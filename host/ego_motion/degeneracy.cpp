#include "host/ego_motion/degeneracy.hpp"

#include <Eigen/Eigenvalues>

namespace tg::ego {

Degeneracy analyse_degeneracy(const Matrix6d& H, const DegeneracyConfig& config) {
  Degeneracy d;
  // S maps an update to scaled coordinates: [lever * rotation; translation].
  Vector6d s;
  s << config.lever_m, config.lever_m, config.lever_m, 1, 1, 1;
  const Vector6d s_inv = s.cwiseInverse();
  const Matrix6d Hs = s_inv.asDiagonal() * H * s_inv.asDiagonal();
  Eigen::SelfAdjointEigenSolver<Matrix6d> es(Hs);
  if (es.info() != Eigen::Success) return d;
  d.eigenvalues = es.eigenvalues();
  d.eigenvectors = es.eigenvectors();
  const double largest = d.eigenvalues(5);
  if (!(largest > 0)) {
    d.degenerate_count = 6;
    return d;
  }
  for (int i = 0; i < 6; ++i) {
    if (d.eigenvalues(i) < config.min_eigen_ratio * largest) ++d.degenerate_count;
  }
  if (d.degenerate_count > 0) {
    const auto U = d.eigenvectors.leftCols(d.degenerate_count);
    for (int axis = 0; axis < 6; ++axis) {
      if (U.row(axis).squaredNorm() > 0.5) d.degenerate_axes |= static_cast<uint8_t>(1u << axis);
    }
  }
  return d;
}

Vector6d observed_step(const Degeneracy& d, const Matrix6d& H, const Vector6d& b, const DegeneracyConfig& config) {
  const int observed = 6 - d.degenerate_count;
  if (observed <= 0) return Vector6d::Zero();
  Vector6d s;
  s << config.lever_m, config.lever_m, config.lever_m, 1, 1, 1;
  const Vector6d s_inv = s.cwiseInverse();
  const Matrix6d Hs = s_inv.asDiagonal() * H * s_inv.asDiagonal();
  const Vector6d bs = s_inv.cwiseProduct(b);
  const Eigen::MatrixXd U = d.eigenvectors.rightCols(observed);
  const Eigen::MatrixXd A = U.transpose() * Hs * U;
  const Eigen::VectorXd y = A.ldlt().solve(-(U.transpose() * bs));
  return s_inv.cwiseProduct(U * y);
}

}  // namespace tg::ego
