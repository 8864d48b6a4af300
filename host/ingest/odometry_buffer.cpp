#include "host/ingest/odometry_buffer.hpp"

#include <algorithm>
#include <cmath>

namespace tg::ingest {

bool OdometryBuffer::add(const tg::odometry& m) {
  if (!m.valid || !std::isfinite(m.chainage_m) || !std::isfinite(m.speed_m_s) || m.speed_m_s < 0) return false;
  if (!samples_.empty() && m.timestamp_ns <= samples_.back().timestamp_ns) return false;
  samples_.push_back(m);
  while (samples_.size() > 2 && samples_.back().timestamp_ns - samples_.front().timestamp_ns > keep_ns_) {
    samples_.pop_front();
  }
  return true;
}

decision::Motion OdometryBuffer::at(int64_t t, int64_t max_extrapolation_ns) const {
  decision::Motion m;
  if (samples_.empty()) return m;
  auto to_motion = [](const tg::odometry& o, double chainage) {
    decision::Motion r;
    r.valid = true;
    r.chainage_m = chainage;
    r.speed_m_s = o.speed_m_s;
    r.direction = o.direction;
    return r;
  };
  const auto& last = samples_.back();
  if (t >= last.timestamp_ns) {
    if (t - last.timestamp_ns > max_extrapolation_ns) return m;
    const double dt = static_cast<double>(t - last.timestamp_ns) * 1e-9;
    return to_motion(last, last.chainage_m + last.direction * last.speed_m_s * dt);
  }
  if (t < samples_.front().timestamp_ns) {
    if (samples_.front().timestamp_ns - t > max_extrapolation_ns) return m;
    const auto& first = samples_.front();
    const double dt = static_cast<double>(t - first.timestamp_ns) * 1e-9;
    return to_motion(first, first.chainage_m + first.direction * first.speed_m_s * dt);
  }
  auto hi = std::lower_bound(samples_.begin(), samples_.end(), t,
                             [](const tg::odometry& o, int64_t v) { return o.timestamp_ns < v; });
  auto lo = hi == samples_.begin() ? hi : std::prev(hi);
  const double span = static_cast<double>(hi->timestamp_ns - lo->timestamp_ns);
  const double w = span > 0 ? static_cast<double>(t - lo->timestamp_ns) / span : 0.0;
  return to_motion(w < 0.5 ? *lo : *hi, lo->chainage_m + w * (hi->chainage_m - lo->chainage_m));
}

}  // namespace tg::ingest
