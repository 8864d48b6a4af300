#include "host/decision/decision.hpp"

#include <tg/obstacle.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <limits>
#include <unordered_map>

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

// A span a plan is checked over reaches this far beyond the obstacles and the arm's faces.
constexpr double kSpanPad_m = 0.5;
// The first metres of the zone, where the heads see a tall object only in part (remember()).
constexpr double kPartialView_m = 3.0;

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

namespace {

// The poses of the way from one pose to another (the actuators moving at once at one speed, each
// stopping at its target) every step_mm of travel, both ends included, in order, while visit says go on.
template <class Visit>
void for_each_path_pose(const std::array<int32_t, 4>& from_mm, const std::array<int32_t, 4>& to_mm, int step_mm, Visit&& visit) {
  const int32_t travel = largest_travel_mm(from_mm, to_mm);
  const int32_t step = std::max(1, step_mm);
  if (!visit(from_mm)) return;
  for (int32_t d = std::min(step, travel); d > 0; d = d == travel ? 0 : std::min(travel, d + step)) {
    std::array<int32_t, 4> pose = from_mm;
    for (size_t k = 0; k < pose.size(); ++k) {
      const int32_t delta = to_mm[k] - from_mm[k];
      pose[k] = from_mm[k] + (delta >= 0 ? std::min(d, delta) : -std::min(d, -delta));
    }
    if (!visit(pose)) return;
  }
}

}  // namespace

double path_clearance(const std::vector<Eigen::Vector2f>& profile, const envelope::EnvelopeConfig& env,
                      const std::array<int32_t, 4>& from_mm, const std::array<int32_t, 4>& to_mm, int step_mm) {
  double least = INFINITY;
  for_each_path_pose(from_mm, to_mm, step_mm, [&](const std::array<int32_t, 4>& pose) {
    least = std::min(least, pose_clearance(profile, env, pose));
    return true;
  });
  return least;
}

namespace {

// A profile and an arm: each antenna's smallest clearing retraction with the arm at r0 (and, asked
// for, the first clearing one from a preferred retraction up).
// Every question here is "does this pose keep the margin?", and the answer is decided point by point:
// a point whose distance to the contour's bounding box is at least the margin keeps it (two
// comparisons), and the first point found nearer than the margin ends the scan, its shortfall
// telling how far the pose must move at least. The poses found are those of the full minimum over
// the profile: at a change of cross-section, 200-300 patches each planned against the ~1000 profile
// points remembered alongside took the host 0.7-4.7 s a cycle, 85 % of it in this search.
class Poser {
 public:
  Poser(const std::vector<Eigen::Vector2f>& profile, const envelope::EnvelopeConfig& env, double margin_m, int step_mm, int max_mm)
      : profile_(profile), env_(env), margin_m_(margin_m), step_mm_(step_mm), max_mm_(max_mm) {
    for (const auto& act : env_.actuators) boxes_.push_back(envelope::bounding_box(act.contour_m));
    first_.assign(env_.actuators.size(), 0);
  }

  bool arm_clears(int32_t r0) const { return shortfall_m(0, arm_offset(r0)) <= 0.0; }
  // The first clearing retraction of antenna a at or above from_mm, or -1.
  int32_t antenna_from(size_t a, int32_t r0, int32_t from_mm) const {
    const auto& act = env_.actuators[a];
    const Eigen::Vector2d base = arm_offset(r0);
    int32_t ra = from_mm;
    for (;;) {
      const double short_m = shortfall_m(a, base + act.retract_direction * (ra * 1e-3));
      if (short_m <= 0.0) return ra;
      // Moving a contour by d (a unit direction) changes no distance by more than d, so no step
      // nearer than a point's shortfall clears: the first clearing step is found without trying each
      // (the step-by-step search was a third of the host's time among catenary frames).
      const auto shortfall_steps = static_cast<int32_t>(std::ceil(short_m * 1e3 / step_mm_ - 1e-9));
      ra += step_mm_ * std::max<int32_t>(1, shortfall_steps);
      if (ra > max_mm_) return -1;
    }
  }
  // Every actuator posed by r keeps the margin (the arm's retraction moves the antennas with it):
  // pose_clearance(profile, env, r) >= margin.
  bool keeps(const std::array<int32_t, 4>& r) const {
    if (env_.actuators.empty()) return true;
    const Eigen::Vector2d base = arm_offset(r[0]);
    if (shortfall_m(0, base) > 0.0) return false;
    for (size_t a = 1; a < env_.actuators.size(); ++a) {
      if (shortfall_m(a, base + env_.actuators[a].retract_direction * (r[a] * 1e-3)) > 0.0) return false;
    }
    return true;
  }
  // With the arm at r0: each antenna's smallest clearing retraction, or false.
  bool least_at(int32_t r0, std::array<int32_t, 4>& r) const {
    if (!arm_clears(r0)) return false;
    r = {r0, 0, 0, 0};
    for (size_t a = 1; a < env_.actuators.size(); ++a) {
      r[a] = antenna_from(a, r0, 0);
      if (r[a] < 0) return false;
    }
    return true;
  }

 private:
  Eigen::Vector2d arm_offset(int32_t r0) const { return env_.actuators[0].retract_direction * (r0 * 1e-3); }
  // 0 when actuator a's contour moved by offset keeps the margin to every profile point; otherwise
  // how far inside the margin one point is (> 0). The scan starts at the point that fell short last
  // time for this contour: the next pose tried usually fails by it too.
  double shortfall_m(size_t a, const Eigen::Vector2d& offset) const {
    const auto& contour = env_.actuators[a].contour_m;
    const envelope::Box box{boxes_[a].lo + offset, boxes_[a].hi + offset};
    const size_t n = profile_.size();
    size_t& first = first_[a];
    for (size_t k = 0; k < n; ++k) {
      // (not (first + k) % n: a division per profile point, up to 30,000 of them per pose tried)
      const size_t i = first + k < n ? first + k : first + k - n;
      const Eigen::Vector2d p = profile_[i].cast<double>();
      // The box's distance bounds the contour's from below (outside the box).
      if (margin_m_ > 0 && envelope::box_distance2(box, p) >= margin_m_ * margin_m_) continue;
      const double c = envelope::signed_distance(contour, p - offset);
      if (c < margin_m_) {
        first = i;
        return margin_m_ - c;
      }
    }
    return 0.0;
  }

  const std::vector<Eigen::Vector2f>& profile_;
  const envelope::EnvelopeConfig& env_;
  double margin_m_;
  int step_mm_, max_mm_;
  std::vector<envelope::Box> boxes_;  // each contour's bounding box at the working position
  mutable std::vector<size_t> first_;                               // per contour: where the next scan starts
};

}  // namespace

bool pose_keeps(const std::vector<Eigen::Vector2f>& profile, const envelope::EnvelopeConfig& env,
                const std::array<int32_t, 4>& retraction_mm, double margin_m) {
  return Poser(profile, env, margin_m, 1, 0).keeps(retraction_mm);  // no search: step and travel unused
}

bool path_keeps(const std::vector<Eigen::Vector2f>& profile, const envelope::EnvelopeConfig& env,
                const std::array<int32_t, 4>& from_mm, const std::array<int32_t, 4>& to_mm, int step_mm, double margin_m) {
  const Poser poser(profile, env, margin_m, 1, 0);
  bool keeps = true;
  for_each_path_pose(from_mm, to_mm, step_mm, [&](const std::array<int32_t, 4>& pose) {
    keeps = poser.keeps(pose);
    return keeps;
  });
  return keeps;
}

int32_t largest_travel_mm(const std::array<int32_t, 4>& a, const std::array<int32_t, 4>& b) {
  int32_t t = 0;
  for (size_t k = 0; k < a.size(); ++k) t = std::max(t, std::abs(a[k] - b[k]));
  return t;
}

Plan plan_retraction(const std::vector<Eigen::Vector2f>& profile, const envelope::EnvelopeConfig& env, double margin_m,
                     int step_mm, int max_mm) {
  Plan plan;
  if (profile.empty() || env.actuators.empty()) return plan;
  const Poser poser(profile, env, margin_m, step_mm, max_mm);
  std::array<int32_t, 4> r{};
  if (poser.least_at(0, r)) {
    plan = {r, true};
    return plan;
  }
  // The arm: coarse steps up, then back down in fine steps to the least that works.
  const int32_t coarse = std::max(step_mm, 50);
  for (int32_t r0 = coarse; r0 <= max_mm + coarse - 1; r0 += coarse) {
    const int32_t hi = std::min<int32_t>(r0, max_mm);
    if (!poser.least_at(hi, r)) continue;
    std::array<int32_t, 4> best = r;
    for (int32_t f = hi - step_mm; f > hi - coarse && f > 0; f -= step_mm) {
      if (!poser.least_at(f, r)) break;
      best = r;
    }
    plan = {best, true};
    return plan;
  }
  return plan;  // nothing within the travel clears it
}

Plan quickest_retraction(const std::vector<Eigen::Vector2f>& profile, const envelope::EnvelopeConfig& env, double margin_m,
                         int step_mm, int max_mm, const std::array<int32_t, 4>& from_mm) {
  Plan best;
  if (profile.empty() || env.actuators.empty()) return best;
  const Poser poser(profile, env, margin_m, step_mm, max_mm);
  int32_t best_travel = 0, best_sum = 0;
  // Each antenna: its least clearing retraction, or the first one from where it is heading, which
  // ever is nearer to that.
  auto consider = [&](int32_t r0) {
    if (r0 < 0 || r0 > max_mm || !poser.arm_clears(r0)) return;
    std::array<int32_t, 4> r{r0, 0, 0, 0};
    for (size_t a = 1; a < env.actuators.size(); ++a) {
      const int32_t least = poser.antenna_from(a, r0, 0);
      if (least < 0) return;
      const int32_t kept = from_mm[a] > least ? poser.antenna_from(a, r0, from_mm[a]) : -1;
      r[a] = kept >= 0 && kept - from_mm[a] < from_mm[a] - least ? kept : least;
    }
    const int32_t travel = largest_travel_mm(r, from_mm);
    int32_t sum = 0;
    for (int32_t v : r) sum += v;
    if (!best.feasible || travel < best_travel || (travel == best_travel && sum < best_sum)) {
      best = {r, true};
      best_travel = travel;
      best_sum = sum;
    }
  };
  // Coarse over the arm's travel, then every step around the best.
  const int32_t coarse = std::max(step_mm, 50);
  for (int32_t r0 = 0; r0 <= max_mm; r0 += coarse) consider(r0);
  consider(max_mm);
  if (best.feasible) {
    const int32_t centre = best.retraction_mm[0];
    for (int32_t r0 = centre - coarse + step_mm; r0 < centre + coarse; r0 += step_mm) consider(r0);
  }
  return best;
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
      if (h.target_mm >= e.target_mm) e.planned_against = h.planned_against;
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
  // either direction of travel: both ends' faces) is forgotten. But the first metres of the zone are
  // seen only in part: there a catenary frame's lower tubes have left the heads' view (drawn world
  // 308: its last view, 3 m ahead, replaced the whole frame by its upper part, and a joint plan for an
  // anchor's wires beyond lowered the arm into the frame, -78 mm). What lies there is added to, not
  // replaced.
  const double front = motion.chainage_m + envelope_.arm_front_x_m, rear = motion.chainage_m + envelope_.arm_rear_x_m;
  const double seen_lo_fwd = front + envelope_.zone_near_m + kPartialView_m, seen_hi_fwd = front + envelope_.zone_far_m;
  const double seen_hi_rev = rear - envelope_.zone_near_m - kPartialView_m, seen_lo_rev = rear - envelope_.zone_far_m;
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
      Remembered r{o.chainage_near_m, o.chainage_far_m, o.profile_yz_m, {}};
      r.clearance_m.reserve(r.profile.size());
      for (const auto& p : r.profile) r.clearance_m.push_back(static_cast<float>(working_clearance_m(p)));
      memory_.push_back(std::move(r));
    }
  }
}

std::optional<Plan> Decision::plan_for_superset(const PlanCache& plans, const std::vector<uint32_t>& key,
                                                const std::vector<Eigen::Vector2f>& own_profile, double plan_margin) const {
  // The largest set planned for already within this one whose plan keeps the arm at its working
  // position: plan_retraction's first branch, each antenna's first clearing step. A pose that clears
  // a set and the points added to it is where that search stops for the larger set too (every
  // earlier step fails the smaller set already), so only the added points need checking. A plan
  // that moves the arm comes from a search whose steps down can stop early: planned anew.
  const std::vector<uint32_t>* best = nullptr;
  const Plan* best_plan = nullptr;
  for (const auto& [k, p] : plans) {
    if (k.size() >= key.size() || (best && k.size() <= best->size())) continue;
    if (!p.plan.feasible || p.plan.retraction_mm[0] != 0) continue;
    if (!std::includes(key.begin(), key.end(), k.begin(), k.end())) continue;
    best = &k;
    best_plan = &p.plan;
  }
  if (best == nullptr) return std::nullopt;
  std::vector<Eigen::Vector2f> added = own_profile;
  std::vector<uint32_t> fresh;
  std::set_difference(key.begin(), key.end(), best->begin(), best->end(), std::back_inserter(fresh));
  for (uint32_t m : fresh) added.insert(added.end(), memory_[m].profile.begin(), memory_[m].profile.end());
  if (!pose_keeps(added, envelope_, best_plan->retraction_mm, plan_margin)) return std::nullopt;
  return *best_plan;
}

void Decision::remembered_between(double lo_m, double hi_m, std::vector<uint32_t>& entries) const {
  entries.clear();
  for (size_t m = 0; m < memory_.size(); ++m) {
    if (memory_[m].hi_m >= lo_m && memory_[m].lo_m <= hi_m) entries.push_back(static_cast<uint32_t>(m));
  }
}

void Decision::append_remembered(double lo_m, double hi_m, std::vector<Eigen::Vector2f>& out) const {
  std::vector<uint32_t> entries;
  remembered_between(lo_m, hi_m, entries);
  gather(entries, nullptr, out);
}

double Decision::working_clearance_m(const Eigen::Vector2f& p) const {
  double least = INFINITY;
  for (const auto& act : envelope_.actuators) least = std::min(least, envelope::signed_distance(act.contour_m, p.cast<double>()));
  return least;
}

void Decision::gather(const std::vector<uint32_t>& entries, const std::vector<Eigen::Vector2f>* own, std::vector<Eigen::Vector2f>& out) const {
  // Per square: the index in out of its point so far, and that point's clearance.
  std::unordered_map<int64_t, std::pair<size_t, float>> cell;
  auto add = [&](const Eigen::Vector2f& p, float clearance_m) {
    const auto [it, fresh] = cell.try_emplace(features::profile_cell(p), out.size(), clearance_m);
    if (fresh) {
      out.push_back(p);
    } else if (clearance_m < it->second.second) {
      out[it->second.first] = p;
      it->second.second = clearance_m;
    }
  };
  if (own)
    for (const auto& p : *own) add(p, static_cast<float>(working_clearance_m(p)));
  for (uint32_t m : entries) {
    const auto& e = memory_[m];
    for (size_t k = 0; k < e.profile.size(); ++k) add(e.profile[k], e.clearance_m[k]);
  }
}

Command Decision::update(std::vector<features::Obstacle>& obstacles, const Motion& motion, int64_t time_ns,
                         const std::vector<features::Obstacle>& blockers) {
  Command cmd;
  remember(obstacles, blockers, motion);
  const double margin = envelope_.margin_m;
  // A plan keeps the margin and the allowance for the measured clearance's error.
  const double plan_margin = margin + config_.clearance_allowance_m;
  const double speed = motion.valid ? motion.speed_m_s : 0.0;
  std::vector<Assessment> assessed(obstacles.size());
  // This cycle's plans, by the remembered entries they were made against (see below).
  PlanCache plans;
  std::vector<uint32_t> key;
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
      std::shared_ptr<const std::vector<Eigen::Vector2f>> planned_against;
      const int32_t steps = static_cast<int32_t>(std::ceil(needed_m * 1000.0 / config_.step_mm - 1e-9));
      a.needed_mm = steps * config_.step_mm;
      a.plan_mm = {};
      a.plan_mm[static_cast<size_t>(o.actuator)] = std::min(config_.max_retraction_mm, a.needed_mm);
      a.clearable = a.needed_mm <= config_.max_retraction_mm;
      if (!o.profile_yz_m.empty()) {
        // Everything the arm will be alongside while it holds this retraction: from where the arm is
        // now to beyond the obstacle (what is seen now and what is remembered, this obstacle included).
        double lo = o.chainage_near_m - kSpanPad_m, hi = o.chainage_far_m + kSpanPad_m;
        if (motion.valid) {
          lo = std::min(lo, motion.chainage_m + envelope_.arm_rear_x_m - kSpanPad_m);
          hi = std::max(hi, motion.chainage_m + envelope_.arm_front_x_m + kSpanPad_m);
        }
        // Obstacles whose spans take in the same remembered entries plan against the same points
        // (each obstacle is itself remembered): one plan for them all. At a change of cross-section
        // 250 patches made about 110 distinct sets.
        remembered_between(lo, hi, key);
        // Its own profile and the remembered ones of key (what append_remembered(lo, hi) gives), gathered.
        auto own_joint = [&] {
          auto joint = std::make_shared<std::vector<Eigen::Vector2f>>();
          gather(key, &o.profile_yz_m, *joint);
          return joint;
        };
        auto [planned, fresh] = plans.try_emplace(key);
        if (fresh) {
          planned->second.joint = own_joint();
          auto known = plan_for_superset(plans, planned->first, o.profile_yz_m, plan_margin);
          planned->second.plan = known ? *known : plan_retraction(*planned->second.joint, envelope_, plan_margin, config_.step_mm,
                                                                  config_.max_retraction_mm);
        }
        planned_against = planned->second.joint;
        Plan plan = planned->second.plan;
        if (!fresh && plan.feasible && !pose_keeps(o.profile_yz_m, envelope_, plan.retraction_mm, plan_margin)) {
          // Not the case while every planned obstacle is remembered (remember() above); should that
          // ever change, this obstacle is planned on its own rather than given a plan that misses it.
          planned_against = own_joint();
          plan = plan_retraction(*planned_against, envelope_, plan_margin, config_.step_mm, config_.max_retraction_mm);
        }
        // The least retraction may be out of reach before the obstacle is (a catenary frame's brace
        // seen 9.5 m ahead: the antenna 900 mm to go, 4.5 s at the arm's 0.2 m/s, with 3.4 s left);
        // then the pose reached soonest from where the arm is heading.
        const double budget_s = a.time_to_reach_s - config_.reaction_s;
        auto travel_s = [&](const Plan& p) {
          return largest_travel_mm(p.retraction_mm, last_command_mm_) * 1e-3 / config_.actuator_speed_m_s;
        };
        // A plan that would move an actuator beyond where the arm is heading, when that pose already
        // clears: the pose it heads to (the least plan took another branch, more antenna and less arm,
        // and its maximum with the holds sent antenna 2 120 mm further for nothing, too late).
        bool beyond = false;
        for (size_t k = 0; k < envelope_.actuators.size(); ++k) beyond = beyond || plan.retraction_mm[k] > last_command_mm_[k];
        std::optional<bool> own_heading;  // for a joint of its own (above)
        auto& heading_clears = planned_against == planned->second.joint ? planned->second.heading_clears : own_heading;
        if (plan.feasible && beyond && !heading_clears) {
          heading_clears = pose_keeps(*planned_against, envelope_, last_command_mm_, plan_margin);
        }
        if (plan.feasible && beyond && *heading_clears) {
          plan.retraction_mm = last_command_mm_;
        } else if (plan.feasible && travel_s(plan) > budget_s) {
          const Plan quick = quickest_retraction(*planned_against, envelope_, plan_margin, config_.step_mm,
                                                 config_.max_retraction_mm, last_command_mm_);
          if (quick.feasible && travel_s(quick) < travel_s(plan)) plan = quick;
        }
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
                  time_ns + static_cast<int64_t>(config_.min_hold_s * 1e9), planned_against});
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
    // its holds: a pose that no plan checked (one obstacle's plan lowers the antenna under a rod,
    // another's swings the arm aside past it; together they put the antenna onto a box beside it,
    // tests/unit/risk/decision_risk_test.cpp). The pose is
    // checked against everything remembered where it is held (the arm's span now to the furthest
    // held obstacle) and what each hold's plan saw; when it does not keep the margin, one plan for
    // all of that replaces it. Without the holds' own profiles a catenary frame's brace, seen in one
    // cycle and missed in the next, was forgotten, and the joint plan undid the retraction it needed.
    double lo = motion.chainage_m + envelope_.arm_rear_x_m - kSpanPad_m, hi = motion.chainage_m + envelope_.arm_front_x_m + kSpanPad_m;
    for (const auto& h : holds_) {
      lo = std::min(lo, h.chainage_lo_m - kSpanPad_m);
      hi = std::max(hi, h.chainage_hi_m + kSpanPad_m);
    }
    std::vector<Eigen::Vector2f> joint;
    append_remembered(lo, hi, joint);
    std::vector<const std::vector<Eigen::Vector2f>*> added;
    for (const auto& h : holds_) {
      const auto* p = h.planned_against.get();
      if (p == nullptr || std::find(added.begin(), added.end(), p) != added.end()) continue;
      added.push_back(p);
      joint.insert(joint.end(), p->begin(), p->end());
    }
    if (!joint.empty() && !pose_keeps(joint, envelope_, cmd.retraction_mm, margin)) {
      const Plan plan = plan_retraction(joint, envelope_, plan_margin, config_.step_mm, config_.max_retraction_mm);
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

  // The way to the command from where the arm is must not lie across what is alongside the arm (its
  // span). What lies ahead is the plans' concern: they pose the arm before it arrives, and a part
  // ahead counted as alongside for the whole of the way made every retraction towards it "blocked".
  bool way_blocked = false, lowering_waits = false;
  const std::array<int32_t, 4> from = reported_mm_.value_or(last_command_mm_);
  if (motion.valid && cmd.retraction_mm != from) {
    const double lo = motion.chainage_m + envelope_.arm_rear_x_m - kSpanPad_m, hi = motion.chainage_m + envelope_.arm_front_x_m + kSpanPad_m;
    std::vector<Eigen::Vector2f> alongside;
    append_remembered(lo, hi, alongside);
    // Worse than both ends and than the margin: only the moving meets it.
    auto blocked = [&](const std::array<int32_t, 4>& a, const std::array<int32_t, 4>& b) {
      const double ends = std::min({margin, pose_clearance(alongside, envelope_, a), pose_clearance(alongside, envelope_, b)});
      return !path_keeps(alongside, envelope_, a, b, config_.step_mm, ends - 1e-6);
    };
    if (!alongside.empty() && blocked(from, cmd.retraction_mm)) {
      // Retract first, lower later (the next cycles lower what the way then allows).
      std::array<int32_t, 4> first = from;
      for (size_t k = 0; k < first.size(); ++k) first[k] = std::max(from[k], cmd.retraction_mm[k]);
      if (!blocked(from, first)) {
        lowering_waits = first != cmd.retraction_mm;
        cmd.retraction_mm = first;
      } else {
        way_blocked = true;
        cmd.risk_level = tg::obstacle::RISK_ALARM;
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
  if (way_blocked) cmd.reason += " (ALARM: something alongside the arm lies across its way to this pose)";
  if (lowering_waits) cmd.reason += (cmd.reason.empty() ? "" : " ") + std::string("(lowering waits: something alongside the arm lies across the way)");
  last_command_mm_ = cmd.retraction_mm;
  return cmd;
}

}  // namespace tg::decision
