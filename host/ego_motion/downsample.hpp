// Voxel-grid downsampling for registration (the dense map keeps every point). Keeps the first point
// of each voxel: cheaper than the centroid and, unlike it, an actual measurement.
#pragma once

#include <Eigen/Core>

#include <vector>

namespace tg::ego {

std::vector<Eigen::Vector3d> voxel_downsample(const std::vector<Eigen::Vector3d>& points_m, double voxel_m);

}  // namespace tg::ego
