#include "firmware/sim/scan_pattern.hpp"

#include <cmath>

namespace tg::sim {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

double radical_inverse(uint64_t k, uint64_t base) {
  double inv = 1.0 / static_cast<double>(base), f = inv, r = 0.0;
  while (k > 0) {
    r += static_cast<double>(k % base) * f;
    k /= base;
    f *= inv;
  }
  return r;
}

double frac(double v) { return v - std::floor(v); }

}  // namespace

ScanPattern::ScanPattern(double fov_horizontal_deg, double fov_vertical_deg, uint64_t seed)
    : half_h_rad_(0.5 * fov_horizontal_deg * kDegToRad), half_v_rad_(0.5 * fov_vertical_deg * kDegToRad) {
  // Cranley-Patterson rotation by the golden ratio multiples of the seed.
  offset_u_ = frac(0.6180339887498949 * static_cast<double>(seed + 1));
  offset_v_ = frac(0.7548776662466927 * static_cast<double>(seed + 1));
}

Eigen::Vector3d ScanPattern::direction(uint64_t k) const {
  const double u = frac(radical_inverse(k + 1, 2) + offset_u_);
  const double v = frac(radical_inverse(k + 1, 3) + offset_v_);
  const double azimuth = (2 * u - 1) * half_h_rad_;
  // Uniform in sin(elevation) gives uniform density per solid angle.
  const double elevation = std::asin((2 * v - 1) * std::sin(half_v_rad_));
  return {std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth), std::sin(elevation)};
}

}  // namespace tg::sim
