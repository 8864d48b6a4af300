#include "host/decision/decision.hpp"

#include <tg/obstacle.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "common/config.hpp"

namespace tg::decision {
namespace {

const char* class_name(int8_t c) {
  switch (c) {
    case tg::obstacle::CLASS_RAISED_OBJECT: return "raised object";
    case tg::obstacle::CLASS_CABLE: return "cable";
    case tg::obstacle::CLASS_ANCHOR_SECTION: return "anchor section";
    case tg::obstacle::CLASS_CATENARY_FRAME: return "catenary frame";
    case tg::obstacle::CLASS_CROSS_SECTION_CHANGE: return "cross-section change";
    default: return "obstacle";
  }
}

}  // namespace

DecisionConfig parse_decision_config(config::Node& n) {
  DecisionConfig c;
  c.step_mm = static_cast<int>(n.integer("step_mm", {1, 500, "mm"}, c.step_mm));
  c.max_retraction_mm = static_cast<int>(n.integer("max_retraction_mm", {10, 1000, "mm"}, c.max_retraction_mm));
  c.min_hold_s = n.number("min_hold_s", {0, 60, "s"}, c.min_hold_s);
  c.actuator_speed_m_s = n.number("actuator_speed_m_s", {0.001, 10, "m/s"}, c.actuator_speed_m_s);
  c.reaction_s = n.number("reaction_s", {0, 10, "s"}, c.reaction_s);
  c.min_points = static_cast<int>(n.integer("min_points", {1, 10000}, c.min_points));
  c.hysteresis_m = n.number("hysteresis_m", {0, 0.1, "m"}, c.hysteresis_m);
  c.log_path = n.text("log_path", std::string());
  n.finish();
  return c;
}

Decision::Decision(DecisionConfig config, envelope::EnvelopeConfig envelope)
    : config_(std::move(config)), envelope_(std::move(envelope)) {}

void Decision::add_hold(const HoldState& h) {
  // The same obstacle seen again updates its hold (by track, or by an overlapping span on the same
  // actuator when it was tracked under another id), so the list stays as long as the obstacles ahead.
  for (auto& e : holds_) {
    const bool same_track = h.track_id > 0 && e.track_id == h.track_id && e.actuator == h.actuator;
    const bool overlapping = e.actuator == h.actuator && h.chainage_lo_m <= e.chainage_hi_m + 0.1 &&
                             e.chainage_lo_m <= h.chainage_hi_m + 0.1;
    if (same_track || overlapping) {
      e.target_mm = std::max(e.target_mm, h.target_mm);
      e.chainage_lo_m = std::min(e.chainage_lo_m, h.chainage_lo_m);
      e.chainage_hi_m = std::max(e.chainage_hi_m, h.chainage_hi_m);
      e.not_before_ns = std::max(e.not_before_ns, h.not_before_ns);
      return;
    }
  }
  holds_.push_back(h);
}

Command Decision::update(std::vector<features::Obstacle>& obstacles, const Motion& motion, int64_t time_ns) {
  Command cmd;
  const double margin = envelope_.margin_m;
  const double speed = motion.valid ? motion.speed_m_s : 0.0;
  std::vector<Assessment> assessed(obstacles.size());
  std::map<int32_t, int8_t> risk_now;
  for (size_t i = 0; i < obstacles.size(); ++i) {
    auto& o = obstacles[i];
    auto& a = assessed[i];
    a.inflated_clearance_m = o.clearance_m - margin;
    a.time_to_reach_s = speed > 0.01 ? std::max(0.0, o.distance_ahead_m) / speed : std::numeric_limits<double>::infinity();
    if (o.points < config_.min_points || o.actuator < 0 || o.actuator >= static_cast<int>(envelope_.actuators.size())) {
      o.risk_level = tg::obstacle::RISK_NONE;
      continue;
    }
    const bool was_warning = o.track_id > 0 && track_risk_.count(o.track_id) && track_risk_[o.track_id] >= tg::obstacle::RISK_WARNING;
    const double enter = was_warning ? config_.hysteresis_m : 0.0;
    if (a.inflated_clearance_m >= enter) {
      o.risk_level = tg::obstacle::RISK_NOTICE;
    } else {
      // Retract by the shortfall from the working position, in whole steps.
      const double needed_m = std::max(0.0, -a.inflated_clearance_m);
      const int32_t steps = static_cast<int32_t>(std::ceil(needed_m * 1000.0 / config_.step_mm - 1e-9));
      a.needed_mm = steps * config_.step_mm;
      a.time_to_move_s = config_.reaction_s + needed_m / config_.actuator_speed_m_s;
      const bool in_time = a.time_to_reach_s >= a.time_to_move_s;
      o.risk_level = in_time && a.needed_mm <= config_.max_retraction_mm ? tg::obstacle::RISK_WARNING : tg::obstacle::RISK_ALARM;
      if (a.needed_mm > 0) {
        add_hold({o.track_id, o.actuator, std::min(config_.max_retraction_mm, a.needed_mm), o.chainage_near_m,
                  o.chainage_far_m, time_ns + static_cast<int64_t>(config_.min_hold_s * 1e9)});
        a.held = true;
      }
    }
    if (o.track_id > 0) risk_now[o.track_id] = o.risk_level;
  }
  track_risk_ = std::move(risk_now);

  // Most urgent first: risk level, then the deepest intrusion, then the nearest.
  std::vector<size_t> order(obstacles.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    const auto &x = obstacles[a], &y = obstacles[b];
    if (x.risk_level != y.risk_level) return x.risk_level > y.risk_level;
    if (x.clearance_m != y.clearance_m) return x.clearance_m < y.clearance_m;
    return x.distance_ahead_m < y.distance_ahead_m;
  });
  std::vector<features::Obstacle> sorted;
  sorted.reserve(obstacles.size());
  for (size_t i : order) {
    sorted.push_back(obstacles[i]);
    cmd.assessments.push_back(assessed[i]);
  }
  obstacles = std::move(sorted);
  for (size_t i = 0; i < obstacles.size(); ++i) {
    const auto& o = obstacles[i];
    cmd.risk_level = std::max(cmd.risk_level, o.risk_level);
    auto& u = cmd.urgent[o.direction < 0 ? 1 : 0];
    if (u < 0 && o.risk_level >= tg::obstacle::RISK_NOTICE) u = static_cast<int>(i);
  }
  cmd.leading = motion.valid && motion.direction < 0 ? 1 : 0;

  // Release holds whose obstacle lies wholly behind the arm in the direction of travel (and that were
  // held long enough). At standstill or without odometry nothing is released.
  if (motion.valid && motion.direction != 0) {
    const double rear = motion.chainage_m + envelope_.arm_rear_x_m, front = motion.chainage_m + envelope_.arm_front_x_m;
    std::erase_if(holds_, [&](const HoldState& h) {
      const bool passed = motion.direction > 0 ? rear > h.chainage_hi_m : front < h.chainage_lo_m;
      return passed && time_ns >= h.not_before_ns;
    });
  }
  for (const auto& h : holds_) {
    auto& r = cmd.retraction_mm[static_cast<size_t>(h.actuator)];
    r = std::max(r, h.target_mm);
  }
  cmd.holds = holds_;

  const int urgent = cmd.urgent_index();
  if (urgent >= 0 && obstacles[static_cast<size_t>(urgent)].risk_level >= tg::obstacle::RISK_WARNING) {
    const auto& o = obstacles[static_cast<size_t>(urgent)];
    const auto& name = envelope_.actuators[static_cast<size_t>(o.actuator)].name;
    char line[256];
    std::snprintf(line, sizeof line, "%s %.1f m ahead, %.0f mm %s %s envelope: retract %s to %d mm%s", class_name(o.obstacle_class),
                  o.distance_ahead_m, std::abs(o.clearance_m) * 1000, o.clearance_m < 0 ? "inside" : "from", name.c_str(),
                  name.c_str(), cmd.retraction_mm[static_cast<size_t>(o.actuator)],
                  o.risk_level >= tg::obstacle::RISK_ALARM ? " (ALARM: cannot retract in time)" : "");
    cmd.reason = line;
  } else if (!holds_.empty()) {
    cmd.reason = "holding retraction until the arm has passed " + std::to_string(holds_.size()) + " obstacle(s)";
  }
  return cmd;
}

}  // namespace tg::decision
