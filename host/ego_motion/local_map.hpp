// The local map registration aligns to: the last few keyframes (downsampled, world frame) in one
// Gaussian voxel map per registration level. A keyframe is added when the train has moved on; the
// oldest is removed exactly (voxel statistics are sums), so memory is bounded by the keyframe count.
#pragma once

#include <deque>
#include <vector>

#include "host/ego_motion/gaussian_voxel_map.hpp"

namespace tg::ego {

class LocalMap {
 public:
  // level_voxels_m: coarse to fine.
  LocalMap(const std::vector<double>& level_voxels_m, const GaussianMapConfig& voxel_config, int max_keyframes);

  void add_keyframe(std::vector<Eigen::Vector3d> world_points_m);
  // Adds points to the newest keyframe (another head's view of the same instant).
  void extend_newest(const std::vector<Eigen::Vector3d>& world_points_m);
  void clear();
  bool empty() const { return keyframes_.empty(); }
  size_t keyframes() const { return keyframes_.size(); }
  size_t voxels() const;  // finest level
  std::vector<const GaussianVoxelMap*> levels() const;

 private:
  std::vector<GaussianVoxelMap> levels_;
  std::deque<std::vector<Eigen::Vector3d>> keyframes_;
  size_t max_keyframes_;
};

}  // namespace tg::ego
