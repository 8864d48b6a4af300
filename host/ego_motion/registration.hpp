// Scan-to-map registration: Gauss-Newton on point-to-distribution residuals against a coarse-to-fine
// set of Gaussian voxel maps (the NDT model, solved with its Hessian like small_gicp's VGICP rather
// than by NDT's line search), with a Geman-McClure robust kernel. Every step is restricted to the
// directions the scan observes (degeneracy.hpp), so the initial guess, the odometry prior, is kept
// along the others. Pure: same inputs, same result.
#pragma once

#include <Eigen/Geometry>

#include <vector>

#include "host/ego_motion/degeneracy.hpp"
#include "host/ego_motion/gaussian_voxel_map.hpp"

namespace tg::ego {

struct RegistrationConfig {
  int max_iterations = 12;            // per level
  double robust_chi2 = 9.0;           // Geman-McClure scale on the squared Mahalanobis distance
  double rotation_eps_rad = 2e-5;     // converged when a step is below both
  double translation_eps_m = 1e-4;
  bool use_degeneracy = true;         // false: plain Gauss-Newton (for comparison)
  DegeneracyConfig degeneracy;
};

struct RegistrationResult {
  Eigen::Isometry3d T_target_source = Eigen::Isometry3d::Identity();  // map (world) from scan (vehicle)
  Matrix6d H = Matrix6d::Zero();      // final Hessian, scan frame, [rotation; translation]
  Vector6d b = Vector6d::Zero();      // final gradient, same frame
  double error = 0;                   // final robust cost (sum)
  int iterations = 0;                 // all levels
  bool converged = false;             // the finest level converged
  int points = 0;                     // source points
  int inliers = 0;                    // with a Gaussian and a residual within the robust scale
  double rms_point_to_plane_m = 0;    // of the inliers, to their voxel's plane: the frame's score
  Degeneracy degeneracy;              // of the final Hessian
};

// levels: coarse to fine; the last one gives H, the score and the inliers.
RegistrationResult align(const std::vector<Eigen::Vector3d>& source_m, const std::vector<const GaussianVoxelMap*>& levels,
                         const Eigen::Isometry3d& initial, const RegistrationConfig& config);

}  // namespace tg::ego
