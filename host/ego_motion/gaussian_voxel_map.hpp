// A voxel map of Gaussians (NDT's grid, kept in a flat hash): each voxel holds the count, sum and
// sum of outer products of the points in it, so that a frame can be added and later removed exactly
// (the local map slides with the train). The fitted Gaussian of a voxel is computed lazily, when
// registration first looks at it after a change. World frame, metres. No I/O.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <vector>

#include "host/ego_motion/voxel_hash.hpp"

namespace tg::ego {

struct GaussianMapConfig {
  double voxel_m = 0.5;
  int min_points = 5;               // fewer points than this give no Gaussian
  double floor_sigma_m = 0.02;      // spread below this is noise: the information is capped there
  double floor_fraction = 0.05;     // ... and at this fraction of the voxel size (coarse maps are smoother)
  double extended_sigma_m = 0.05;   // a direction spread wider than this is the extent of a surface or line
  double extended_weight = 0.05;    // ... and is down-weighted: the mean of a patch does not say where
                                    // along the patch a new point lies (what makes NDT slide in a tube)
};

struct VoxelGaussian {
  Eigen::Vector3d mean_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();  // 1/m^2
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();      // direction of least spread
  bool valid = false;
};

class GaussianVoxelMap {
 public:
  explicit GaussianVoxelMap(GaussianMapConfig config = {});

  // Adds (sign +1) or removes (sign -1, the same points added before) points, world frame.
  void update(const std::vector<Eigen::Vector3d>& points_m, int sign);
  // The Gaussian of the voxel containing p, or nullptr when that voxel has too few points.
  const VoxelGaussian* lookup(const Eigen::Vector3d& p_m) const;
  void clear();

  double voxel_m() const { return config_.voxel_m; }
  size_t voxels() const { return live_; }
  const GaussianMapConfig& config() const { return config_; }

 private:
  struct Voxel {
    uint64_t key = 0;
    int32_t count = 0;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();        // relative to the voxel corner
    Eigen::Matrix3d sum_outer = Eigen::Matrix3d::Zero();  // relative to the voxel corner
    mutable bool dirty = true;
    mutable VoxelGaussian fit;
  };
  void fit(Voxel& v) const;
  void compact();

  GaussianMapConfig config_;
  double inv_voxel_m_;
  VoxelHash index_;
  mutable std::vector<Voxel> voxels_;
  size_t live_ = 0;  // voxels with at least one point
};

}  // namespace tg::ego
