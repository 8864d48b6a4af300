#include "host/ego_motion/gaussian_voxel_map.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>

namespace tg::ego {

GaussianVoxelMap::GaussianVoxelMap(GaussianMapConfig config)
    : config_(config), inv_voxel_m_(1.0 / config.voxel_m), index_(4096) {}

void GaussianVoxelMap::clear() {
  index_.reset(4096);
  voxels_.clear();
  live_ = 0;
}

void GaussianVoxelMap::update(const std::vector<Eigen::Vector3d>& points_m, int sign) {
  for (const auto& p : points_m) {
    const uint64_t key = voxel_key(p, inv_voxel_m_);
    int32_t i = VoxelHash::kNone;
    if (sign < 0) {
      i = index_.find(key);
      if (i == VoxelHash::kNone) continue;  // removing a point that was never added: nothing to undo
    } else {
      bool inserted = false;
      i = index_.insert(key, static_cast<int32_t>(voxels_.size()), inserted);
      if (inserted) {
        voxels_.push_back({});
        voxels_.back().key = key;
      }
    }
    Voxel& v = voxels_[static_cast<size_t>(i)];
    const Eigen::Vector3d rel = p - voxel_corner(key, config_.voxel_m);
    if (v.count == 0 && sign > 0) ++live_;
    v.count += sign;
    v.sum += sign * rel;
    v.sum_outer += sign * (rel * rel.transpose());
    v.dirty = true;
    if (v.count <= 0) {
      // Exactly empty again: reset so that rounding residue cannot build up.
      if (v.count == 0) --live_;
      v.count = 0;
      v.sum.setZero();
      v.sum_outer.setZero();
    }
  }
  // Voxels the train has left behind stay in the table empty; drop them once they dominate it.
  if (voxels_.size() > 4096 && voxels_.size() > 3 * live_) compact();
}

void GaussianVoxelMap::compact() {
  std::vector<Voxel> kept;
  kept.reserve(live_ * 2);
  for (auto& v : voxels_) {
    if (v.count > 0) kept.push_back(std::move(v));
  }
  voxels_ = std::move(kept);
  index_.reset(voxels_.size() * 2);
  bool inserted = false;
  for (size_t i = 0; i < voxels_.size(); ++i) index_.insert(voxels_[i].key, static_cast<int32_t>(i), inserted);
}

const VoxelGaussian* GaussianVoxelMap::lookup(const Eigen::Vector3d& p_m) const {
  const int32_t i = index_.find(voxel_key(p_m, inv_voxel_m_));
  if (i == VoxelHash::kNone) return nullptr;
  Voxel& v = voxels_[static_cast<size_t>(i)];
  if (v.count < config_.min_points) return nullptr;
  if (v.dirty) fit(v);
  return v.fit.valid ? &v.fit : nullptr;
}

void GaussianVoxelMap::fit(Voxel& v) const {
  v.dirty = false;
  const double n = v.count;
  const Eigen::Vector3d mean_rel = v.sum / n;
  const Eigen::Matrix3d cov = v.sum_outer / n - mean_rel * mean_rel.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(cov);
  const double floor_m = std::max(config_.floor_sigma_m, config_.floor_fraction * config_.voxel_m);
  const double floor2 = floor_m * floor_m;
  const double extended2 = config_.extended_sigma_m * config_.extended_sigma_m;
  Eigen::Vector3d info;
  for (int k = 0; k < 3; ++k) {
    const double lambda = std::max(es.eigenvalues()(k), floor2);
    info(k) = (lambda > extended2 ? config_.extended_weight : 1.0) / lambda;
  }
  const Eigen::Matrix3d& vecs = es.eigenvectors();
  v.fit.mean_m = mean_rel + voxel_corner(v.key, config_.voxel_m);
  v.fit.information = vecs * info.asDiagonal() * vecs.transpose();
  v.fit.normal = vecs.col(0);
  v.fit.valid = v.fit.information.allFinite();
}

}  // namespace tg::ego
