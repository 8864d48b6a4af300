// Deterministic randomness for the simulator: the splitmix64 mixer (seeds of frames, blocks, pixels)
// and smooth value noise on a unit lattice for the lining's relief and texture, a pure function of
// the point and the seed, without period along the track (x is hashed in full), and cheap enough to
// evaluate at every LiDAR return. Header only.
#pragma once

#include <Eigen/Core>

#include <array>
#include <cmath>
#include <cstdint>
#include <random>

namespace tg::sim {

// splitmix64's finaliser: a well-mixed 64-bit value of any 64-bit input.
inline uint64_t mix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

// Fast per-frame randomness (sensor noise): a xorshift64* generator, and standard normal samples
// from a fixed table of 65536 (cheaper than a normal distribution per point, and plenty for noise).
class FastRandom {
 public:
  explicit FastRandom(uint64_t seed) : state_(seed | 1) {}
  uint64_t next() {
    state_ ^= state_ >> 12;
    state_ ^= state_ << 25;
    state_ ^= state_ >> 27;
    return state_ * 0x2545f4914f6cdd1dull;
  }
  double uniform() { return static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0); }  // [0, 1)
  double normal() { return table()[next() >> 48]; }

 private:
  static const std::array<float, 65536>& table() {
    static const std::array<float, 65536> t = [] {
      std::array<float, 65536> a{};
      std::mt19937_64 g(12345);
      std::normal_distribution<float> n(0.0f, 1.0f);
      for (auto& v : a) v = n(g);
      return a;
    }();
    return t;
  }
  uint64_t state_;
};

namespace noise_detail {

struct Table {
  std::array<uint16_t, 1024> perm;
  std::array<float, 1024> value;  // uniform in [-1, 1]
};

inline const Table& table() {
  static const Table t = [] {
    Table tt{};
    uint64_t s = 0x1234567ull;
    for (int i = 0; i < 1024; ++i) tt.perm[static_cast<size_t>(i)] = static_cast<uint16_t>(i);
    for (int i = 1023; i > 0; --i) {  // Fisher-Yates with splitmix
      s = mix64(s);
      std::swap(tt.perm[static_cast<size_t>(i)], tt.perm[static_cast<size_t>(s % static_cast<uint64_t>(i + 1))]);
    }
    for (auto& v : tt.value) {
      s = mix64(s);
      v = static_cast<float>(static_cast<double>(s >> 11) * (2.0 / 9007199254740992.0) - 1.0);
    }
    return tt;
  }();
  return t;
}

}  // namespace noise_detail

// Value noise in [-1, 1]: lattice values uniform in [-1, 1], smoothstep interpolation. Its rms is
// 0.370 (26/35 of the variance survives the interpolation per dimension).
inline double value_noise(const Eigen::Vector3d& q, uint64_t seed) {
  const auto& t = noise_detail::table();
  const double fx = std::floor(q.x()), fy = std::floor(q.y()), fz = std::floor(q.z());
  const double ux = q.x() - fx, uy = q.y() - fy, uz = q.z() - fz;
  const double wx = ux * ux * (3 - 2 * ux), wy = uy * uy * (3 - 2 * uy), wz = uz * uz * (3 - 2 * uz);
  const auto ix = static_cast<int64_t>(fx);
  const auto iy = static_cast<uint64_t>(static_cast<int64_t>(fy)), iz = static_cast<uint64_t>(static_cast<int64_t>(fz));
  double acc = 0;
  for (int dx = 0; dx < 2; ++dx) {
    const uint64_t hx = mix64(static_cast<uint64_t>(ix + dx) ^ (seed * 0x9e3779b97f4a7c15ull));
    const double ax = dx ? wx : 1 - wx;
    for (int dy = 0; dy < 2; ++dy) {
      const uint64_t hy = t.perm[(hx + iy + static_cast<uint64_t>(dy)) & 1023];
      const double axy = ax * (dy ? wy : 1 - wy);
      acc += axy * ((1 - wz) * t.value[t.perm[(hy + iz) & 1023]] + wz * t.value[t.perm[(hy + iz + 1) & 1023]]);
    }
  }
  return acc;
}

}  // namespace tg::sim
