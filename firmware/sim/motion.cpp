#include "firmware/sim/motion.hpp"

#include <algorithm>
#include <cmath>

namespace tg::sim {
namespace {

// Below this speed the train stands still (direction_at, rests_from_ns).
constexpr double kStill_m_s = 0.01;

}  // namespace

void ConstantSpeedMotion::set_profile(std::vector<SpeedStep> steps) {
  steps_ = std::move(steps);
  if (steps_.empty()) {
    knots_.reset();
    return;
  }
  auto knots = std::make_shared<std::vector<Knot>>();
  double t = 0, s = 0, v = direction * speed_m_s;
  for (const auto& step : steps_) {
    const double dv = step.to_m_s - v;
    if (std::abs(dv) > 1e-12 && step.accel_m_s2 > 0) {
      const double a = std::copysign(step.accel_m_s2, dv), dur = std::abs(dv) / step.accel_m_s2;
      knots->push_back({t, s, v, a});
      t += dur;
      s += v * dur + 0.5 * a * dur * dur;
    }
    v = step.to_m_s;
    if (step.hold_s > 0) {
      knots->push_back({t, s, v, 0.0});
      t += step.hold_s;
      s += v * step.hold_s;
    }
  }
  knots->push_back({t, s, v, 0.0});
  knots_ = std::move(knots);
}

const std::vector<ConstantSpeedMotion::Knot>& ConstantSpeedMotion::knots() const {
  static const std::vector<Knot> none;
  return knots_ ? *knots_ : none;
}

const ConstantSpeedMotion::Knot* ConstantSpeedMotion::knot_at(double t_s) const {
  if (!knots_ || t_s < 0) return nullptr;
  const auto& k = *knots_;
  auto it = std::upper_bound(k.begin(), k.end(), t_s, [](double t, const Knot& n) { return t < n.t_s; });
  return &*(it - 1);  // k.front().t_s == 0 <= t_s
}

double ConstantSpeedMotion::chainage_at(int64_t t_ns) const {
  const double t = static_cast<double>(t_ns - epoch_ns) * 1e-9;
  if (const Knot* k = knot_at(t)) {
    const double dt = t - k->t_s;
    return start_chainage_m + k->s_m + k->v_m_s * dt + 0.5 * k->a_m_s2 * dt * dt;
  }
  return start_chainage_m + direction * speed_m_s * t;  // constant speed, or before the profile starts
}

double ConstantSpeedMotion::velocity_at(int64_t t_ns) const {
  const double t = static_cast<double>(t_ns - epoch_ns) * 1e-9;
  if (const Knot* k = knot_at(t)) return k->v_m_s + k->a_m_s2 * (t - k->t_s);
  return direction * speed_m_s;
}

double ConstantSpeedMotion::acceleration_at(int64_t t_ns) const {
  const Knot* k = knot_at(static_cast<double>(t_ns - epoch_ns) * 1e-9);
  return k ? k->a_m_s2 : 0.0;
}

int ConstantSpeedMotion::direction_at(int64_t t_ns) const {
  const double v = velocity_at(t_ns);
  return std::abs(v) < kStill_m_s ? 0 : (v > 0 ? 1 : -1);
}

std::optional<int64_t> ConstantSpeedMotion::rests_from_ns() const {
  // The last knot's speed is kept for ever.
  if (!knots_) return speed_m_s < kStill_m_s ? std::optional<int64_t>(epoch_ns) : std::nullopt;
  const Knot& last = knots_->back();
  if (std::abs(last.v_m_s) >= kStill_m_s) return std::nullopt;
  return epoch_ns + static_cast<int64_t>(std::llround(last.t_s * 1e9));
}

int64_t ConstantSpeedMotion::sim_time_ns(int64_t wall_ns) const {
  return epoch_ns + static_cast<int64_t>(std::llround(static_cast<double>(wall_ns - epoch_ns) * time_scale));
}

int64_t ConstantSpeedMotion::wall_time_ns(int64_t sim_ns) const {
  return epoch_ns + static_cast<int64_t>(std::llround(static_cast<double>(sim_ns - epoch_ns) / time_scale));
}

}  // namespace tg::sim
