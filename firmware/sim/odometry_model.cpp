#include "firmware/sim/odometry_model.hpp"

#include <algorithm>
#include <cmath>

namespace tg::sim {

OdometryModel::OdometryModel(const ConstantSpeedMotion& motion, const OdometryErrors& errors)
    : motion_(motion), errors_(errors) {}

double OdometryModel::slip_factor(double a, double v) const {
  if (errors_.slip_fraction <= 0 || a == 0) return 1.0;
  const double amount = errors_.slip_fraction * std::min(1.0, std::abs(a) / errors_.slip_full_at_m_s2);
  return a * v >= 0 ? 1.0 + amount : 1.0 - amount;  // traction: the wheel spins; braking: it slides
}

double OdometryModel::wheel_distance_m(int64_t t_ns) const {
  const double scale = 1.0 + errors_.scale_error;
  const double t = static_cast<double>(t_ns - motion_.epoch_ns) * 1e-9;
  const auto& knots = motion_.knots();
  if (knots.empty() || t <= 0) return scale * motion_.direction * motion_.speed_m_s * t;
  // Wheel distance over dt of one knot; a speed passing through zero changes traction into braking.
  auto piece = [&](double v0, double a, double dt) {
    if (a != 0 && v0 * a < 0) {
      const double t_zero = -v0 / a;
      if (dt <= t_zero) return slip_factor(a, v0) * (v0 * dt + 0.5 * a * dt * dt);
      const double rest = dt - t_zero;
      return slip_factor(a, v0) * (v0 * t_zero + 0.5 * a * t_zero * t_zero) + slip_factor(a, a) * 0.5 * a * rest * rest;
    }
    return slip_factor(a, v0) * (v0 * dt + 0.5 * a * dt * dt);
  };
  double w = 0.0;
  for (size_t i = 0; i < knots.size(); ++i) {
    const double end = i + 1 < knots.size() ? knots[i + 1].t_s : INFINITY;
    const double dt = std::min(t, end) - knots[i].t_s;
    w += piece(knots[i].v_m_s, knots[i].a_m_s2, dt);
    if (t <= end) break;
  }
  return scale * w;
}

OdometryReading OdometryModel::at(int64_t t_ns) const {
  OdometryReading r;
  const double w = wheel_distance_m(t_ns);
  const int64_t window_ns = static_cast<int64_t>(errors_.speed_window_s * 1e9);
  const double w_before = wheel_distance_m(t_ns - window_ns);
  double travelled = w, step = w - w_before;
  if (errors_.pulses_per_m > 0) {
    r.pulse_count = static_cast<int64_t>(std::floor(w * errors_.pulses_per_m));
    const auto before = static_cast<int64_t>(std::floor(w_before * errors_.pulses_per_m));
    travelled = static_cast<double>(r.pulse_count) / errors_.pulses_per_m;
    step = static_cast<double>(r.pulse_count - before) / errors_.pulses_per_m;
  }
  r.chainage_m = motion_.start_chainage_m + travelled;
  r.speed_m_s = std::abs(step) / errors_.speed_window_s;
  r.direction = r.speed_m_s < errors_.standstill_m_s ? 0 : (step > 0 ? 1 : -1);
  return r;
}

}  // namespace tg::sim
