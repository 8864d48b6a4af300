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

// Least signed distance of the profile to a contour moved by offset.
double least_clearance(const std::vector<Eigen::Vector2f>& profile, const envelope::Polygon& contour, const Eigen::Vector2d& offset) {
  double least = INFINITY;
  for (const auto& p : profile) least = std::min(least, envelope::signed_distance(contour, p.cast<double>() - offset));
  return least;
}

}  // namespace

double pose_clearance(const std::vector<Eigen::Vector2f>& profile, const envelope::EnvelopeConfig& env,
                      const std::array<int32_t, 4>& retraction_mm) {
  double least = INFINITY;
  if (env.actuators.empty()) return least;
  const Eigen::Vector2d arm_offset = env.actuators[0].retract_direction * (retraction_mm[0] * 1e-3);
  for (size_t a = 0; a < env.actuators.size(); ++a) {
    const auto& act = env.actuators[a];
    const Eigen::Vector2d offset = a == 0 ? arm_offset : Eigen::Vector2d(arm_offset + act.retract_direction * (retraction_mm[a] * 1e-3));
    least = std::min(least, least_clearance(profile, act.contour_m, offset));
  }
  return least;
}

Plan plan_retraction(const std::vector<Eigen::Vector2f>& profile, const envelope::EnvelopeConfig& env, double margin_m,
                     int step_mm, int max_mm) {
  Plan plan;
  if (profile.empty() || env.actuators.empty()) return plan;
  const auto& arm = env.actuators[0];
  // With the arm at r0: each antenna's smallest clearing retraction, or false.
  auto antennas_at = [&](int32_t r0, std::array<int32_t, 4>& r) {
    const Eigen::Vector2d arm_offset = arm.retract_direction * (r0 * 1e-3);
    if (least_clearance(profile, arm.contour_m, arm_offset) < margin_m) return false;
    r = {r0, 0, 0, 0};
    for (size_t a = 1; a < env.actuators.size(); ++a) {
      const auto& act = env.actuators[a];
      int32_t ra = 0;
      for (;;) {
        const double c = least_clearance(profile, act.contour_m, arm_offset + act.retract_direction * (ra * 1e-3));
        if (c >= margin_m) break;
        // Moving a contour by d (a unit direction) changes no distance by more than d, so no step
        // nearer than the shortfall clears: the first clearing step is found without trying each
        // (the step-by-step search was a third of the host's time among catenary frames).
        const auto shortfall_steps = static_cast<int32_t>(std::ceil((margin_m - c) * 1e3 / step_mm - 1e-9));
        ra += step_mm * std::max<int32_t>(1, shortfall_steps);
        if (ra > max_mm) return false;
      }
      r[a] = ra;
    }
    return true;
  };
  std::array<int32_t, 4> r{};
  if (antennas_at(0, r)) {
    plan = {r, true};
    return plan;
  }
  // The arm: coarse steps up, then back down in fine steps to the least that works.
  const int32_t coarse = std::max(step_mm, 50);
  for (int32_t r0 = coarse; r0 <= max_mm + coarse - 1; r0 += coarse) {
    const int32_t hi = std::min<int32_t>(r0, max_mm);
    if (!antennas_at(hi, r)) continue;
    std::array<int32_t, 4> best = r;
    for (int32_t f = hi - step_mm; f > hi - coarse && f > 0; f -= step_mm) {
      if (!antennas_at(f, r)) break;
      best = r;
    }
    plan = {best, true};
    return plan;
  }
  return plan;  // nothing within the travel clears it
}

DecisionConfig parse_decision_config(config::Node& n) {
  DecisionConfig c;
  c.step_mm = static_cast<int>(n.integer("step_mm", {1, 500, "mm"}, c.step_mm));
  c.max_retraction_mm = static_cast<int>(n.integer("max_retraction_mm", {10, 1000, "mm"}, c.max_retraction_mm));
  c.min_hold_s = n.number("min_hold_s", {0, 60, "s"}, c.min_hold_s);
  c.actuator_speed_m_s = n.number("actuator_speed_m_s", {0.001, 10, "m/s"}, c.actuator_speed_m_s);
  c.reaction_s = n.number("reaction_s", {0, 10, "s"}, c.reaction_s);
  c.min_points = static_cast<int>(n.integer("min_points", {1, 10000}, c.min_points));
  c.hysteresis_m = n.number("hysteresis_m", {0, 0.1, "m"}, c.hysteresis_m);
  c.clearance_allowance_m = n.number("clearance_allowance_m", {0, 0.1, "m"}, c.clearance_allowance_m);
  c.notice_min_height_m = n.number("notice_min_height_m", {0, 1, "m"}, c.notice_min_height_m);
  c.notice_min_sightings = static_cast<int>(n.integer("notice_min_sightings", {1, 100}, c.notice_min_sightings));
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

void Decision::remember(const std::vector<features::Obstacle>& obstacles, const std::vector<features::Obstacle>& blockers,
                        const Motion& motion) {
  if (!motion.valid) return;
  // What the heads see this cycle replaces what was remembered there; what the arm has passed (in
  // either direction of travel: both ends' faces) is forgotten.
  const double front = motion.chainage_m + envelope_.arm_front_x_m, rear = motion.chainage_m + envelope_.arm_rear_x_m;
  const double seen_lo_fwd = front + envelope_.zone_near_m, seen_hi_fwd = front + envelope_.zone_far_m;
  const double seen_hi_rev = rear - envelope_.zone_near_m, seen_lo_rev = rear - envelope_.zone_far_m;
  const bool fwd = motion.direction >= 0, rev = motion.direction <= 0;
  std::erase_if(memory_, [&](const Remembered& m) {
    const bool seen = (fwd && m.lo_m >= seen_lo_fwd && m.hi_m <= seen_hi_fwd) || (rev && m.lo_m >= seen_lo_rev && m.hi_m <= seen_hi_rev);
    const bool passed = motion.direction > 0 ? m.hi_m < rear - 1.0 : (motion.direction < 0 ? m.lo_m > front + 1.0 : false);
    const bool far = m.hi_m < rear - 30.0 || m.lo_m > front + 30.0;
    return seen || passed || far;
  });
  for (const auto* list : {&obstacles, &blockers}) {
    for (const auto& o : *list) {
      if (o.points < config_.min_points || o.profile_yz_m.empty()) continue;
      memory_.push_back({o.chainage_near_m, o.chainage_far_m, o.profile_yz_m});
    }
  }
}

Command Decision::update(std::vector<features::Obstacle>& obstacles, const Motion& motion, int64_t time_ns,
                         const std::vector<features::Obstacle>& blockers) {
  Command cmd;
  remember(obstacles, blockers, motion);
  const double margin = envelope_.margin_m;
  const double speed = motion.valid ? motion.speed_m_s : 0.0;
  std::vector<Assessment> assessed(obstacles.size());
  std::map<int32_t, int8_t> risk_now;
  // Sightings per track; tracks unseen for a while are forgotten (ids are never reused).
  std::erase_if(sightings_, [&](const auto& e) { return time_ns - e.second.last_ns > 10'000'000'000LL; });
  for (const auto& o : obstacles) {
    if (o.track_id <= 0) continue;
    auto& seen = sightings_[o.track_id];
    if (seen.cycles == 0 || seen.last_ns != time_ns) ++seen.cycles;
    seen.last_ns = time_ns;
  }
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
      // Untracked (no history to confirm it by): a notice at once.
      const bool confirmed = o.track_id <= 0 || sightings_[o.track_id].cycles >= config_.notice_min_sightings;
      o.risk_level = o.height_m >= config_.notice_min_height_m && confirmed ? tg::obstacle::RISK_NOTICE : tg::obstacle::RISK_NONE;
    } else {
      // Retract by the shortfall from the working position, in whole steps; with a profile, the
      // retraction of every actuator that clears it (which may be the arm's, or none).
      const double needed_m = std::max(0.0, config_.clearance_allowance_m - a.inflated_clearance_m);
      const int32_t steps = static_cast<int32_t>(std::ceil(needed_m * 1000.0 / config_.step_mm - 1e-9));
      a.needed_mm = steps * config_.step_mm;
      a.plan_mm = {};
      a.plan_mm[static_cast<size_t>(o.actuator)] = std::min(config_.max_retraction_mm, a.needed_mm);
      a.clearable = a.needed_mm <= config_.max_retraction_mm;
      if (!o.profile_yz_m.empty()) {
        // Everything the arm will be alongside while it holds this retraction: from where the arm is
        // now to beyond the obstacle (what is seen now and what is remembered, this obstacle included).
        const double pad = 0.5;
        double lo = o.chainage_near_m - pad, hi = o.chainage_far_m + pad;
        if (motion.valid) {
          lo = std::min(lo, motion.chainage_m + envelope_.arm_rear_x_m - pad);
          hi = std::max(hi, motion.chainage_m + envelope_.arm_front_x_m + pad);
        }
        std::vector<Eigen::Vector2f> joint = o.profile_yz_m;
        for (const auto& m : memory_) {
          if (m.hi_m < lo || m.lo_m > hi) continue;
          joint.insert(joint.end(), m.profile.begin(), m.profile.end());
        }
        const Plan plan = plan_retraction(joint, envelope_, margin + config_.clearance_allowance_m, config_.step_mm,
                                          config_.max_retraction_mm);
        a.clearable = plan.feasible;
        // Not clearable: everything as far as it goes (the operator is alarmed to stop the train).
        a.plan_mm = plan.feasible ? plan.retraction_mm : std::array<int32_t, 4>{};
        if (!plan.feasible) a.plan_mm.fill(config_.max_retraction_mm);
        a.needed_mm = a.plan_mm[static_cast<size_t>(o.actuator)];
      }
      int32_t largest = 0;
      for (size_t k = 0; k < envelope_.actuators.size(); ++k) largest = std::max(largest, a.plan_mm[k]);
      a.time_to_move_s = config_.reaction_s + largest * 1e-3 / config_.actuator_speed_m_s;
      const bool in_time = a.time_to_reach_s >= a.time_to_move_s;
      o.risk_level = in_time && a.clearable ? tg::obstacle::RISK_WARNING : tg::obstacle::RISK_ALARM;
      for (size_t k = 0; k < envelope_.actuators.size(); ++k) {
        if (a.plan_mm[k] <= 0) continue;
        add_hold({o.track_id, static_cast<int>(k), a.plan_mm[k], o.chainage_near_m, o.chainage_far_m,
                  time_ns + static_cast<int64_t>(config_.min_hold_s * 1e9)});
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
  bool combined_unclearable = false;
  if (!holds_.empty() && motion.valid) {
    // The holds come from plans made one obstacle at a time, and each actuator takes the largest of
    // its holds: a pose that no plan checked. One plan retracted antenna 2 fully, another pulled the
    // arm 650 mm in, and together they put antenna 2 81 mm into a catenary frame's drop. The pose is
    // checked against everything remembered where it is held (the arm's span now to the furthest
    // held obstacle); when it does not keep the margin, one plan for all of that replaces it.
    const double pad = 0.5;
    double lo = motion.chainage_m + envelope_.arm_rear_x_m - pad, hi = motion.chainage_m + envelope_.arm_front_x_m + pad;
    for (const auto& h : holds_) {
      lo = std::min(lo, h.chainage_lo_m - pad);
      hi = std::max(hi, h.chainage_hi_m + pad);
    }
    std::vector<Eigen::Vector2f> joint;
    for (const auto& m : memory_) {
      if (m.hi_m < lo || m.lo_m > hi) continue;
      joint.insert(joint.end(), m.profile.begin(), m.profile.end());
    }
    if (!joint.empty() && pose_clearance(joint, envelope_, cmd.retraction_mm) < margin) {
      const Plan plan = plan_retraction(joint, envelope_, margin + config_.clearance_allowance_m, config_.step_mm,
                                        config_.max_retraction_mm);
      if (plan.feasible) {
        cmd.retraction_mm = plan.retraction_mm;
      } else {
        // As for one obstacle that nothing clears: everything as far as it goes, and the alarm.
        combined_unclearable = true;
        cmd.risk_level = tg::obstacle::RISK_ALARM;
        for (size_t k = 0; k < envelope_.actuators.size(); ++k) cmd.retraction_mm[k] = config_.max_retraction_mm;
      }
    }
  }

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
  if (combined_unclearable) cmd.reason += " (ALARM: no retraction clears all held obstacles together)";
  return cmd;
}

}  // namespace tg::decision
