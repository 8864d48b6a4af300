// The baseline: pcl::NormalDistributionsTransform (PCL 1.13, single-threaded). Only pcl_ndt.cpp
// includes PCL, so that the rest of the benchmark compiles like the product.
#pragma once

#include <Eigen/Geometry>

#include <vector>

namespace tg::bench {

struct NdtSettings {
  double resolution_m = 1.0;
  double step_size_m = 0.1;
  double epsilon = 0.01;
  int max_iterations = 35;
};

struct NdtResult {
  Eigen::Isometry3d T_target_source = Eigen::Isometry3d::Identity();
  double target_ms = 0;  // setInputTarget (voxel grid build)
  double align_ms = 0;
  bool converged = false;
  int iterations = 0;
};

NdtResult pcl_ndt(const std::vector<Eigen::Vector3d>& target, const std::vector<Eigen::Vector3d>& source,
                  const Eigen::Isometry3d& guess, const NdtSettings& settings);

}  // namespace tg::bench
