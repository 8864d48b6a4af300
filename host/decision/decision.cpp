#include "host/decision/decision.hpp"

#include <tg/obstacle.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/config.hpp"

namespace tg::decision {

DecisionConfig parse_decision_config(config::Node& n) {
  DecisionConfig c;
  c.step_mm = static_cast<int>(n.integer("step_mm", {1, 500, "mm"}, c.step_mm));
  c.max_retraction_mm = static_cast<int>(n.integer("max_retraction_mm", {10, 1000, "mm"}, c.max_retraction_mm));
  c.min_hold_s = n.number("min_hold_s", {0, 60, "s"}, c.min_hold_s);
  c.actuator_speed_m_s = n.number("actuator_speed_m_s", {0.001, 10, "m/s"}, c.actuator_speed_m_s);
  c.reaction_s = n.number("reaction_s", {0, 10, "s"}, c.reaction_s);
  c.min_points = static_cast<int>(n.integer("min_points", {1, 10000}, c.min_points));
  n.finish();
  return c;
}

Decision::Decision(DecisionConfig config, envelope::EnvelopeConfig envelope)
    : config_(config), envelope_(std::move(envelope)) {}

void Decision::add_hold(const Hold& h) {
  // The same obstacle seen again (same actuator and direction, release point within a metre) updates
  // its hold instead of adding one, so the list stays as long as the obstacles ahead.
  for (auto& e : holds_) {
    if (e.actuator == h.actuator && e.direction == h.direction && std::abs(e.release_chainage_m - h.release_chainage_m) < 1.0) {
      e.target_mm = std::max(e.target_mm, h.target_mm);
      e.release_chainage_m = h.direction > 0 ? std::max(e.release_chainage_m, h.release_chainage_m)
                                             : std::min(e.release_chainage_m, h.release_chainage_m);
      e.not_before_ns = std::max(e.not_before_ns, h.not_before_ns);
      return;
    }
  }
  holds_.push_back(h);
}

Command Decision::update(std::vector<features::Obstacle>& obstacles, const Motion& motion, int64_t time_ns) {
  Command cmd;
  const double margin = envelope_.margin_m;
  for (auto& o : obstacles) {
    if (o.points < config_.min_points || o.actuator < 0) {
      o.risk_level = tg::obstacle::RISK_NONE;
      continue;
    }
    const double inflated = o.clearance_m - margin;
    if (inflated >= 0) {
      o.risk_level = o.clearance_m < envelope_.monitor_band_m ? tg::obstacle::RISK_NOTICE : tg::obstacle::RISK_NONE;
      continue;
    }
    // Retract by the shortfall from the working position, in whole steps.
    const double needed_m = -inflated;
    const int32_t target = std::min<int32_t>(
        config_.max_retraction_mm, static_cast<int32_t>(std::ceil(needed_m * 1000.0 / config_.step_mm)) * config_.step_mm);
    const double time_to_reach_s = motion.speed_m_s > 0.01 ? o.distance_ahead_m / motion.speed_m_s : 1e9;
    const double time_to_move_s = config_.reaction_s + needed_m / config_.actuator_speed_m_s;
    o.risk_level = time_to_reach_s < time_to_move_s ? tg::obstacle::RISK_ALARM : tg::obstacle::RISK_WARNING;
    const int dir = motion.direction != 0 ? motion.direction : 1;
    add_hold({o.actuator, target, dir > 0 ? o.chainage_far_m : o.chainage_near_m, dir,
              time_ns + static_cast<int64_t>(config_.min_hold_s * 1e9)});
  }
  for (const auto& o : obstacles) cmd.risk_level = std::max(cmd.risk_level, o.risk_level);
  // Most urgent first: risk level, then the deepest intrusion.
  std::stable_sort(obstacles.begin(), obstacles.end(), [](const auto& a, const auto& b) {
    if (a.risk_level != b.risk_level) return a.risk_level > b.risk_level;
    return a.clearance_m < b.clearance_m;
  });
  if (!obstacles.empty() && obstacles.front().risk_level >= tg::obstacle::RISK_WARNING) cmd.urgent = 0;

  // Release holds whose obstacle the arm has passed (and that were held long enough).
  if (motion.valid) {
    std::erase_if(holds_, [&](const Hold& h) {
      const double trailing = motion.chainage_m + (h.direction > 0 ? envelope_.arm_rear_x_m : envelope_.arm_front_x_m);
      const bool passed = h.direction > 0 ? trailing > h.release_chainage_m : trailing < h.release_chainage_m;
      return passed && time_ns >= h.not_before_ns;
    });
  }
  for (const auto& h : holds_) {
    auto& r = cmd.retraction_mm[static_cast<size_t>(h.actuator)];
    r = std::max(r, h.target_mm);
  }
  if (cmd.urgent >= 0) {
    const auto& o = obstacles[static_cast<size_t>(cmd.urgent)];
    char line[256];
    std::snprintf(line, sizeof line, "obstacle %.1f m ahead, %.0f mm %s %s envelope: retract %s to %d mm",
                  o.distance_ahead_m, std::abs(o.clearance_m) * 1000, o.clearance_m < 0 ? "inside" : "from",
                  envelope_.actuators[static_cast<size_t>(o.actuator)].name.c_str(),
                  envelope_.actuators[static_cast<size_t>(o.actuator)].name.c_str(),
                  cmd.retraction_mm[static_cast<size_t>(o.actuator)]);
    cmd.reason = line;
  } else if (!holds_.empty()) {
    cmd.reason = "holding retraction until the arm has passed " + std::to_string(holds_.size()) + " obstacle(s)";
  }
  return cmd;
}

}  // namespace tg::decision
