#include "host/ego_motion/local_map.hpp"

namespace tg::ego {

LocalMap::LocalMap(const std::vector<double>& level_voxels_m, const GaussianMapConfig& voxel_config, int max_keyframes)
    : max_keyframes_(static_cast<size_t>(max_keyframes)) {
  for (double v : level_voxels_m) {
    GaussianMapConfig c = voxel_config;
    c.voxel_m = v;
    levels_.emplace_back(c);
  }
}

void LocalMap::add_keyframe(std::vector<Eigen::Vector3d> world_points_m) {
  for (auto& level : levels_) level.update(world_points_m, +1);
  keyframes_.push_back(std::move(world_points_m));
  while (keyframes_.size() > max_keyframes_) {
    for (auto& level : levels_) level.update(keyframes_.front(), -1);
    keyframes_.pop_front();
  }
}

void LocalMap::extend_newest(const std::vector<Eigen::Vector3d>& world_points_m) {
  if (keyframes_.empty()) return;
  for (auto& level : levels_) level.update(world_points_m, +1);
  keyframes_.back().insert(keyframes_.back().end(), world_points_m.begin(), world_points_m.end());
}

void LocalMap::clear() {
  for (auto& level : levels_) level.clear();
  keyframes_.clear();
}

size_t LocalMap::voxels() const { return levels_.empty() ? 0 : levels_.back().voxels(); }

std::vector<const GaussianVoxelMap*> LocalMap::levels() const {
  std::vector<const GaussianVoxelMap*> out;
  for (const auto& level : levels_) out.push_back(&level);
  return out;
}

}  // namespace tg::ego
