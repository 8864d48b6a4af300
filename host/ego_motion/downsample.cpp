#include "host/ego_motion/downsample.hpp"

#include "host/ego_motion/voxel_hash.hpp"

namespace tg::ego {

std::vector<Eigen::Vector3d> voxel_downsample(const std::vector<Eigen::Vector3d>& points_m, double voxel_m) {
  std::vector<Eigen::Vector3d> out;
  if (points_m.empty()) return out;
  const double inv = 1.0 / voxel_m;
  VoxelHash seen(points_m.size() / 2 + 16);
  out.reserve(points_m.size() / 2);
  for (const auto& p : points_m) {
    bool inserted = false;
    seen.insert(voxel_key(p, inv), 0, inserted);
    if (inserted) out.push_back(p);
  }
  return out;
}

}  // namespace tg::ego
