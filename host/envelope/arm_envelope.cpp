#include "host/envelope/arm_envelope.hpp"

#include <limits>

#include "common/config.hpp"

namespace tg::envelope {

EnvelopeConfig parse_envelope_config(config::Node& n) {
  EnvelopeConfig c;
  c.margin_m = n.number("margin_m", {0, 0.5, "m"}, c.margin_m);
  c.monitor_band_m = n.number("monitor_band_m", {0, 2, "m"}, c.monitor_band_m);
  const auto zone = n.numbers("zone_ahead_m", 2, {0, 100, "m"}, std::vector<double>{c.zone_near_m, c.zone_far_m});
  c.zone_near_m = zone[0];
  c.zone_far_m = zone[1];
  if (c.zone_far_m <= c.zone_near_m) {
    throw config::Error(n.key_path("zone_ahead_m"), std::to_string(zone[0]) + ", " + std::to_string(zone[1]),
                        "[near, far] with far > near");
  }
  const auto arm_x = n.numbers("arm_x_extent_m", 2, {-20, 20, "m"}, std::vector<double>{c.arm_rear_x_m, c.arm_front_x_m});
  c.arm_rear_x_m = arm_x[0];
  c.arm_front_x_m = arm_x[1];
  for (auto& a : n.list("actuators")) {
    ActuatorShape s;
    s.name = a.text("name");
    const auto dir = a.numbers("retract_direction", 2, {-1, 1});
    s.retract_direction = Eigen::Vector2d(dir[0], dir[1]);
    if (s.retract_direction.norm() < 1e-6) {
      throw config::Error(a.key_path("retract_direction"), "[0, 0]", "a non-zero (y, z) direction");
    }
    s.retract_direction.normalize();
    const auto flat = a.numbers("contour_m", 0, {-50, 50, "m"});
    if (flat.size() % 2 != 0) {
      throw config::Error(a.key_path("contour_m"), std::to_string(flat.size()) + " numbers", "pairs y, z of vertices");
    }
    for (size_t i = 0; i + 1 < flat.size(); i += 2) s.contour_m.emplace_back(flat[i], flat[i + 1]);
    if (auto problem = simple_polygon_problem(s.contour_m)) {
      throw config::Error(a.key_path("contour_m"), s.name, "a simple polygon: " + *problem);
    }
    a.finish();
    c.actuators.push_back(std::move(s));
  }
  for (auto& m : n.list("monitor_contours", false)) {
    MonitorShape s;
    s.name = m.text("name");
    const auto flat = m.numbers("contour_m", 0, {-50, 50, "m"});
    if (flat.size() % 2 != 0) {
      throw config::Error(m.key_path("contour_m"), std::to_string(flat.size()) + " numbers", "pairs y, z of vertices");
    }
    for (size_t i = 0; i + 1 < flat.size(); i += 2) s.contour_m.emplace_back(flat[i], flat[i + 1]);
    if (auto problem = simple_polygon_problem(s.contour_m)) {
      throw config::Error(m.key_path("contour_m"), s.name, "a simple polygon: " + *problem);
    }
    m.finish();
    c.monitor.push_back(std::move(s));
  }
  if (c.actuators.empty() || c.actuators.size() > 4) {
    throw config::Error(n.key_path("actuators"), std::to_string(c.actuators.size()) + " entries",
                        "1 to 4 actuators (arm first, then antennas)");
  }
  n.finish();
  return c;
}

ArmEnvelope::ArmEnvelope(EnvelopeConfig config) : config_(std::move(config)) { set_retraction_mm({0, 0, 0, 0}); }

void ArmEnvelope::set_retraction_mm(const std::array<int32_t, 4>& r) {
  posed_.clear();
  boxes_.clear();
  const Eigen::Vector2d arm_offset = config_.actuators[0].retract_direction * (r[0] * 1e-3);
  for (size_t i = 0; i < config_.actuators.size(); ++i) {
    const auto& a = config_.actuators[i];
    Eigen::Vector2d offset = arm_offset;
    if (i > 0) offset += a.retract_direction * (r[i] * 1e-3);
    Polygon p = a.contour_m;
    for (auto& v : p) v += offset;
    boxes_.push_back(bounding_box(p));
    posed_.push_back(std::move(p));
  }
}

Clearance ArmEnvelope::clearance(const Eigen::Vector2d& yz) const {
  Clearance best{std::numeric_limits<double>::infinity(), -1};
  for (size_t i = 0; i < posed_.size(); ++i) {
    // A contour whose box is no nearer than the best so far cannot be nearer (features ask this for
    // every point of every obstacle: 70,000 at a change of cross-section).
    const double box2 = box_distance2(boxes_[i], yz);  // > 0: outside the box, so outside the contour, and at least this far
    if (box2 > 0 && (best.plain_m < 0 || box2 >= best.plain_m * best.plain_m)) continue;
    const double d = signed_distance(posed_[i], yz);
    if (d < best.plain_m) best = {d, static_cast<int>(i)};
  }
  return best;
}

double ArmEnvelope::distance_ahead_m(double x_m, int direction) const {
  return direction >= 0 ? x_m - config_.arm_front_x_m : config_.arm_rear_x_m - x_m;
}

}  // namespace tg::envelope
