// A flat open-addressing hash table from voxel key to a slot index, shared by downsampling and the
// local map. why: registration does one lookup per point per iteration (tens of thousands per
// frame), and std::unordered_map's node chasing costs more than the arithmetic around it.
#pragma once

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <vector>

namespace tg::ego {

// 21 bits per axis (+-2^20 voxels: +-262 km at 0.25 m), so that a key never equals kEmptyKey.
inline uint64_t voxel_key(const Eigen::Vector3d& p, double inv_voxel_m) {
  const auto q = [&](double v) {
    return static_cast<uint64_t>(static_cast<int64_t>(std::floor(v * inv_voxel_m)) + (1 << 20)) & 0x1FFFFFu;
  };
  return (q(p.x()) << 42) | (q(p.y()) << 21) | q(p.z());
}

// Corner of the voxel of a key, for statistics kept relative to it (bounded magnitudes: exact removal).
inline Eigen::Vector3d voxel_corner(uint64_t key, double voxel_m) {
  const auto c = [&](uint64_t v) { return (static_cast<double>(static_cast<int64_t>(v & 0x1FFFFFu) - (1 << 20))) * voxel_m; };
  return {c(key >> 42), c(key >> 21), c(key)};
}

class VoxelHash {
 public:
  static constexpr uint64_t kEmptyKey = ~0ull;
  static constexpr int32_t kNone = -1;

  explicit VoxelHash(size_t expected = 1024) { reset(expected); }

  // Empties the table, sized for `expected` keys at a load factor below one half.
  void reset(size_t expected) {
    size_t cap = 16;
    while (cap < expected * 2) cap <<= 1;
    keys_.assign(cap, kEmptyKey);
    values_.assign(cap, kNone);
    mask_ = cap - 1;
    size_ = 0;
  }
  void clear() { reset(keys_.size() / 2); }

  int32_t find(uint64_t key) const {
    for (size_t i = slot(key);; i = (i + 1) & mask_) {
      if (keys_[i] == key) return values_[i];
      if (keys_[i] == kEmptyKey) return kNone;
    }
  }

  // Value of key; inserts `value_if_new` when absent (inserted tells which happened).
  int32_t insert(uint64_t key, int32_t value_if_new, bool& inserted) {
    if ((size_ + 1) * 2 > keys_.size()) grow();
    for (size_t i = slot(key);; i = (i + 1) & mask_) {
      if (keys_[i] == key) {
        inserted = false;
        return values_[i];
      }
      if (keys_[i] == kEmptyKey) {
        keys_[i] = key;
        values_[i] = value_if_new;
        ++size_;
        inserted = true;
        return value_if_new;
      }
    }
  }

  size_t size() const { return size_; }

 private:
  size_t slot(uint64_t key) const {
    key ^= key >> 31;
    key *= 0x9E3779B97F4A7C15ull;
    return static_cast<size_t>(key >> 17) & mask_;
  }
  void grow() {
    std::vector<uint64_t> keys = std::move(keys_);
    std::vector<int32_t> values = std::move(values_);
    keys_.assign(keys.size() * 2, kEmptyKey);
    values_.assign(keys.size() * 2, kNone);
    mask_ = keys_.size() - 1;
    size_ = 0;
    bool inserted = false;
    for (size_t i = 0; i < keys.size(); ++i) {
      if (keys[i] != kEmptyKey) insert(keys[i], values[i], inserted);
    }
  }

  std::vector<uint64_t> keys_;
  std::vector<int32_t> values_;
  size_t mask_ = 0;
  size_t size_ = 0;
};

}  // namespace tg::ego
