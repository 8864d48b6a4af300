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
  Matrix6d inverse = Matrix6d::Zero();
  for (int i = 0; i < 6; ++i) {
    if (d.eigenvalues(i) < config.min_eigen_ratio * largest) {
      ++d.degenerate_count;
      continue;
    }
    inverse += d.eigenvectors.col(i) * d.eigenvectors.col(i).transpose() / d.eigenvalues(i);
  }
  // delta = -H^+ g restricted to the observed subspace, back in the original coordinates.
  d.step = s_inv.asDiagonal() * inverse * s_inv.asDiagonal();
  if (d.degenerate_count > 0) {
    const auto U = d.eigenvectors.leftCols(d.degenerate_count);
    for (int axis = 0; axis < 6; ++axis) {
      if (U.row(axis).squaredNorm() > 0.5) d.degenerate_axes |= static_cast<uint8_t>(1u << axis);
    }
  }
  return d;
}

}  // namespace tg::ego
