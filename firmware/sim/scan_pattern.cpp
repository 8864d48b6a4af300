#include "firmware/sim/scan_pattern.hpp"

#include <cmath>

namespace tg::sim {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
// R2 sequence: 1/g and 1/g^2 for the plastic number g (x^3 = x + 1).
constexpr double kAlphaU = 0.7548776662466927600495088963585286918946;
constexpr double kAlphaV = 0.5698402909980532659113999581195686136427;

double frac(double v) { return v - std::floor(v); }

// frac(offset + k * alpha), exact for any 64-bit k (k split so that no product loses the fraction).
double term(uint64_t k, double alpha, double offset) {
  const double hi = static_cast<double>(k >> 24), lo = static_cast<double>(k & 0xffffff);
  const double alpha_hi = frac(alpha * 16777216.0);
  return frac(offset + frac(hi * alpha_hi) + frac(lo * alpha));
}

}  // namespace

ScanPattern::ScanPattern(double fov_horizontal_deg, double fov_vertical_deg, uint64_t seed)
    : half_h_rad_(0.5 * fov_horizontal_deg * kDegToRad), sin_half_v_(std::sin(0.5 * fov_vertical_deg * kDegToRad)) {
  // Per-head shift by the golden ratio multiples of the seed (a Cranley-Patterson rotation).
  offset_u_ = frac(0.6180339887498949 * static_cast<double>(seed + 1));
  offset_v_ = frac(0.4142135623730950 * static_cast<double>(seed + 1));
}

Beam ScanPattern::from_unit(double u, double v) const {
  Beam b;
  b.azimuth_rad = (2 * u - 1) * half_h_rad_;
  // Uniform in sin(elevation) gives uniform density per solid angle.
  const double sin_el = (2 * v - 1) * sin_half_v_;
  b.elevation_rad = std::asin(sin_el);
  const double cos_el = std::sqrt(1 - sin_el * sin_el);
  b.direction = {cos_el * std::cos(b.azimuth_rad), cos_el * std::sin(b.azimuth_rad), sin_el};
  return b;
}

Beam ScanPattern::beam(uint64_t k) const { return from_unit(term(k, kAlphaU, offset_u_), term(k, kAlphaV, offset_v_)); }

Eigen::Vector3d ScanPattern::direction(uint64_t k) const { return beam(k).direction; }

void ScanPattern::fill(uint64_t first, size_t count, std::vector<Beam>& out) const {
  double u = term(first, kAlphaU, offset_u_), v = term(first, kAlphaV, offset_v_);
  out.reserve(out.size() + count);
  for (size_t i = 0; i < count; ++i) {
    out.push_back(from_unit(u, v));
    u += kAlphaU;
    if (u >= 1.0) u -= 1.0;
    v += kAlphaV;
    if (v >= 1.0) v -= 1.0;
  }
}

}  // namespace tg::sim
