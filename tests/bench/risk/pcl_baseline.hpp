// PCL's EuclideanClusterExtraction (k-d tree) and MomentOfInertiaEstimation (OBB), behind a plain
// Eigen interface: PCL stays in pcl_baseline.cpp, the one translation unit that includes it.
#pragma once

#include <Eigen/Core>

#include <vector>

namespace tg::bench {

struct PclCluster {
  int points = 0;
  Eigen::Vector3f obb_size = Eigen::Vector3f::Zero();  // MomentOfInertiaEstimation::getOBB extents
  Eigen::Vector3f centre = Eigen::Vector3f::Zero();
};

// Clusters (tolerance, min, max as PCL) and the OBB of each.
std::vector<PclCluster> pcl_cluster_and_describe(const std::vector<Eigen::Vector3f>& points, double tolerance_m,
                                                 int min_points, int max_points);
// Clustering only: cluster sizes, largest first.
std::vector<int> pcl_cluster_sizes(const std::vector<Eigen::Vector3f>& points, double tolerance_m, int min_points,
                                   int max_points);

}  // namespace tg::bench
