#include "host/tools/eval/scorer.hpp"

#include <tg/obstacle.hpp>

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <set>

#include "firmware/sim/alignment.hpp"

namespace tg::eval {
namespace {

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}
double percentile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double pos = p * static_cast<double>(v.size() - 1);
  const auto i = static_cast<size_t>(pos);
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}
std::vector<double> absolute(std::vector<double> v) {
  for (auto& x : v) x = std::abs(x);
  return v;
}
double mean(const std::vector<double>& v) { return v.empty() ? NAN : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size()); }

// printf into a string; the attribute lets the compiler check every call's format against its arguments.
__attribute__((format(printf, 1, 2))) std::string fmt(const char* f, ...) {
  char b[256];
  va_list args;
  va_start(args, f);
  std::vsnprintf(b, sizeof b, f, args);
  va_end(args);
  return b;
}
std::string count(int k, int n) { return std::to_string(k) + "/" + std::to_string(n); }
std::string yes_no(bool ok) { return ok ? "yes" : "no"; }

// The truth about one obstacle at time t, interpolated between the samples around it.
class TruthTimeline {
 public:
  explicit TruthTimeline(const TruthRecord& r) : r_(r) {
    for (size_t k = 0; k < r.samples.size(); ++k)
      for (size_t i = 0; i < r.samples[k].obstacles.size(); ++i) index_[{k, r.samples[k].obstacles[i].id}] = i;
  }
  std::optional<ObstacleState> at(int32_t id, int64_t t) const {
    const auto& s = r_.samples;
    if (s.empty() || t < s.front().t_ns || t > s.back().t_ns) return std::nullopt;
    auto it = std::lower_bound(s.begin(), s.end(), t, [](const TruthSample& a, int64_t x) { return a.t_ns < x; });
    const size_t k1 = static_cast<size_t>(it - s.begin()), k0 = k1 == 0 ? 0 : k1 - 1;
    const ObstacleState* a = find(k0, id);
    const ObstacleState* b = find(k1, id);
    if (!a && !b) return std::nullopt;
    if (!a || !b || k0 == k1) return a ? *a : *b;
    const double f = static_cast<double>(t - s[k0].t_ns) / static_cast<double>(s[k1].t_ns - s[k0].t_ns);
    ObstacleState o = f < 0.5 ? *a : *b;
    o.distance_ahead_m = a->distance_ahead_m + f * (b->distance_ahead_m - a->distance_ahead_m);
    if (std::isfinite(a->threat_ahead_m) && std::isfinite(b->threat_ahead_m)) o.threat_ahead_m = a->threat_ahead_m + f * (b->threat_ahead_m - a->threat_ahead_m);
    o.centroid_vehicle_m = a->centroid_vehicle_m + f * (b->centroid_vehicle_m - a->centroid_vehicle_m);
    if (a->in_zone && b->in_zone) {
      o.clearance_zone_m = a->clearance_zone_m + f * (b->clearance_zone_m - a->clearance_zone_m);
      o.clearance_zone_now_m = a->clearance_zone_now_m + f * (b->clearance_zone_now_m - a->clearance_zone_now_m);
    }
    return o;
  }

 private:
  const ObstacleState* find(size_t k, int32_t id) const {
    auto it = index_.find({k, id});
    return it == index_.end() ? nullptr : &r_.samples[k].obstacles[it->second];
  }
  const TruthRecord& r_;
  std::map<std::pair<size_t, int32_t>, size_t> index_;
};

struct Matched {
  int64_t t_ns;
  const tg::obstacle* report;
  ObstacleState truth;
  double geometry_distance_m;
  double seen_ahead_m;  // where the reported part is: its (matched, so true) centroid ahead of the arm
};

bool counted(const Matched& m, const TruthHeader& h) { return m.seen_ahead_m >= h.zone_near_m - 0.5 && m.seen_ahead_m <= h.zone_far_m + 0.5; }

// The obstacle's clearance as the system reported it in one cycle against the truth: a large obstacle
// (a catenary frame, an anchor section) crosses the watched band in several places and is reported as
// several parts, each with the clearance of that part, while the truth is the least clearance of the
// whole obstacle in the zone. So the comparison is per cycle: the least clearance of its reports
// (what the decision acts on) against the truth's least. The reports are in time order.
struct CycleClearance {
  double error_m, error_now_m;  // reported - true, at the working position and at the arm's pose
};
std::vector<CycleClearance> cycle_clearances(const std::vector<Matched>& ms, const TruthHeader& h) {
  std::vector<CycleClearance> out;
  for (size_t i = 0; i < ms.size();) {
    size_t j = i;
    double least = INFINITY, least_now = INFINITY;
    const ObstacleState* truth = nullptr;
    for (; j < ms.size() && ms[j].t_ns == ms[i].t_ns; ++j) {
      if (!counted(ms[j], h) || !ms[j].truth.in_zone) continue;
      least = std::min(least, ms[j].report->clearance_mm * 1e-3);
      least_now = std::min(least_now, ms[j].report->clearance_now_mm * 1e-3);
      truth = &ms[j].truth;
    }
    if (truth) out.push_back({least - truth->clearance_zone_m, least_now - truth->clearance_zone_now_m});
    i = j;
  }
  return out;
}

}  // namespace

Score score(const TruthRecord& truth, const SystemRun& run, const EvalConfig& cfg) {
  Score out;
  out.scenario = truth.header.scenario;
  const auto& h = truth.header;
  const sim::ConstantSpeedMotion motion = h.motion();
  const sim::Alignment alignment(h.curvature_per_m);
  const TruthTimeline timeline(truth);
  if (!truth.samples.empty()) {
    out.chainage_from_m = truth.samples.front().chainage_m;
    out.chainage_to_m = truth.samples.back().chainage_m;
    out.duration_s = static_cast<double>(truth.samples.back().t_ns - truth.samples.front().t_ns) * 1e-9;
    for (size_t k = 1; k < truth.samples.size(); ++k) out.km += std::abs(truth.samples[k].chainage_m - truth.samples[k - 1].chainage_m) / 1000.0;
  }
  const int64_t t_first = truth.samples.empty() ? 0 : truth.samples.front().t_ns;
  const int64_t t_last = truth.samples.empty() ? 0 : truth.samples.back().t_ns;

  // Per obstacle: when it entered the zone, and the least clearance of the arm when alongside it.
  std::map<int32_t, ObstacleScore> scores;
  std::set<int32_t> entered;  // the part that matters came within the far edge
  for (size_t k = 0; k < truth.samples.size(); ++k) {
    const auto& s = truth.samples[k];
    double least_at_arm = INFINITY;
    for (const auto& o : s.obstacles) {
      auto t = truth.obstacles.find(o.id);
      if (t == truth.obstacles.end()) continue;
      if (o.in_zone && !scores.count(o.id)) {
        ObstacleScore& sc = scores[o.id];
        const TruthObstacle& to = t->second;
        sc.id = to.id;
        sc.kind = to.kind;
        sc.obstacle_class = to.obstacle_class;
        sc.chainage_m = to.centroid_m.x();
        sc.width_m = to.width_m;
        sc.protrusion_m = to.protrusion_m;
        sc.clearance_working_m = to.clearance_working_m;
        sc.volume_m3 = to.volume_m3;
        sc.in_detection_width = to.in_detection_width;
        sc.compact = to.compact;
        sc.recess = to.recess;
        sc.expected_detection = (to.kind == "raised_object" || to.kind == "cable") && to.in_detection_width &&
                                // (half a millimetre: the truth's surface sampling, not a tolerance of the requirement)
                                to.protrusion_m >= cfg.min_height_m - 5e-4 && to.width_m >= cfg.min_width_m - 5e-4;
        sc.expected_warning = !to.recess && to.clearance_working_m - h.margin_m <= -cfg.intrusion_m;
      }
      // Entering the zone: when the part that matters (for an obstacle that must be warned, the part
      // that intrudes; else its nearest point) first comes within the far edge, between two samples.
      auto sc = scores.find(o.id);
      if (sc != scores.end() && !entered.count(o.id)) {
        const bool threat = sc->second.expected_warning;
        const double d = threat ? o.threat_ahead_m : o.distance_ahead_m;
        // Within the far edge and not behind the arm's trailing face: after a reversal what the train
        // stopped short of lies behind it ("ahead" of the new leading end is negative).
        if (d <= h.zone_far_m && d >= h.arm_rear_x_m - h.arm_front_x_m) {
          entered.insert(o.id);
          sc->second.entered_zone_ns = s.t_ns;
          if (k > 0) {
            for (const auto& p : truth.samples[k - 1].obstacles) {
              const double dp = threat ? p.threat_ahead_m : p.distance_ahead_m;
              if (p.id != o.id || !std::isfinite(dp) || dp <= d) continue;
              const double f = std::clamp((dp - h.zone_far_m) / (dp - d), 0.0, 1.0);
              sc->second.entered_zone_ns = truth.samples[k - 1].t_ns + static_cast<int64_t>(f * static_cast<double>(s.t_ns - truth.samples[k - 1].t_ns));
            }
          }
        }
      }
      if (o.at_arm) {
        least_at_arm = std::min(least_at_arm, o.clearance_arm_m);
        if (sc != scores.end() && !(sc->second.min_clearance_arm_m <= o.clearance_arm_m)) sc->second.min_clearance_arm_m = o.clearance_arm_m;
      }
    }
    if (std::isfinite(least_at_arm)) out.arm_clearance.emplace_back(s.chainage_m, least_at_arm);
  }
  // An obstacle must be warned once its intruding part has come within the zone's far edge. One that
  // entered the zone by a part that does not intrude (an anchor section's wires at running height,
  // 20 m before the anchor) while the train stopped or reversed before the anchor came within 20 m
  // was owed no warning: it is a detection, like any other obstacle in the zone.
  for (auto& [id, sc] : scores)
    if (sc.expected_warning && !entered.count(id)) sc.expected_warning = false;

  // Match every report of every cycle to the geometry its centroid lies on.
  std::vector<const tg::obstacle_list*> lists;
  for (const auto& l : run.lists)
    if (l.timestamp_ns >= t_first && l.timestamp_ns <= t_last) lists.push_back(&l);
  std::sort(lists.begin(), lists.end(), [](const tg::obstacle_list* a, const tg::obstacle_list* b) { return a->timestamp_ns < b->timestamp_ns; });
  out.cycles = static_cast<int64_t>(lists.size());
  std::map<int32_t, std::vector<Matched>> matched;
  struct Unmatched {
    double chainage_m;
    int64_t t_ns;
    int8_t risk;
  };
  std::vector<Unmatched> unmatched;
  for (const auto* l : lists) {
    const double s_v = motion.chainage_at(l->timestamp_ns);
    for (const auto& o : l->obstacles) {
      const Eigen::Vector3d c_v(o.centroid_mm[0] * 1e-3, o.centroid_mm[1] * 1e-3, o.centroid_mm[2] * 1e-3);
      const Eigen::Vector3d p = alignment.track_from_local(s_v, c_v);
      const TruthObstacle* best = nullptr;
      double best_d = INFINITY;
      for (const auto& [id, t] : truth.obstacles) {
        if (t.s_max_m < p.x() - 2.0 || t.s_min_m > p.x() + 2.0) continue;
        double d = INFINITY;
        for (const auto& part : t.parts) d = std::min(d, sim::signed_distance(part, p));
        d = std::max(d, 0.0);
        if (d < best_d) best_d = d, best = &t;
      }
      const bool is_match = best && best_d <= cfg.match_radius_m;
      const auto state = is_match ? timeline.at(best->id, l->timestamp_ns) : std::nullopt;
      out.points.push_back({is_match ? best->centroid_m.x() : p.x(), o.distance_ahead_mm * 1e-3, o.clearance_mm * 1e-3, o.risk_level, is_match,
                            static_cast<double>(l->timestamp_ns - h.epoch_ns) * 1e-9, p, best ? best->id : 0, best_d});
      if (!is_match) {
        // A report at RISK_NONE is the system saying there is nothing to watch: not a false detection.
        if (o.risk_level >= tg::obstacle::RISK_NOTICE) unmatched.push_back({p.x(), l->timestamp_ns, o.risk_level});
        continue;
      }
      const double seen = l->direction >= 0 ? c_v.x() - h.arm_front_x_m : h.arm_rear_x_m - c_v.x();
      if (state) matched[best->id].push_back({l->timestamp_ns, &o, *state, best_d, seen});
    }
  }

  // Per obstacle: detection, warning, errors.
  for (auto& [id, sc] : scores) {
    const TruthObstacle& t = truth.obstacles.at(id);
    std::vector<double> pos, size, vol, clr, cls;
    for (const auto& m : matched[id]) {
      // Only what is reported in the zone counts (with half a metre for the part's extent).
      if (!counted(m, h)) continue;
      if (++sc.reports == 1) sc.first_detection_m = m.seen_ahead_m;
      if (sc.reports >= cfg.min_reports) sc.detected = true;
      // A warning counts while the part that intrudes is still at least the near edge ahead.
      const double lead = sc.expected_warning ? m.truth.threat_ahead_m : m.seen_ahead_m;
      if (!sc.warned && m.report->risk_level >= tg::obstacle::RISK_WARNING && lead >= h.zone_near_m) {
        sc.warned = true;
        sc.first_warning_m = lead;
        sc.warning_delay_s = static_cast<double>(m.t_ns - sc.entered_zone_ns) * 1e-9;
      }
      const Eigen::Vector3d c_v(m.report->centroid_mm[0] * 1e-3, m.report->centroid_mm[1] * 1e-3, m.report->centroid_mm[2] * 1e-3);
      if (t.compact) {
        pos.push_back((c_v - m.truth.centroid_vehicle_m).norm());
        Eigen::Vector3d reported(m.report->size_mm[0] * 1e-3, m.report->size_mm[1] * 1e-3, m.report->size_mm[2] * 1e-3);
        std::sort(reported.data(), reported.data() + 3, std::greater<>());
        size.push_back((reported - t.size_m).cwiseAbs().maxCoeff());
        if (t.volume_m3 > 0) vol.push_back((m.report->volume_cm3 * 1e-6 - t.volume_m3) / t.volume_m3);
      } else {
        pos.push_back(m.geometry_distance_m);
      }
      cls.push_back(m.report->obstacle_class == t.obstacle_class ? 1.0 : 0.0);
    }
    for (const auto& c : cycle_clearances(matched[id], h)) clr.push_back(c.error_m);
    if (!sc.detected) sc.first_detection_m = NAN;
    sc.position_error_m = median(pos);
    sc.size_error_m = median(size);
    sc.volume_error = median(vol);
    sc.clearance_error_m = median(clr);
    sc.class_accuracy = mean(cls);
    out.obstacles.push_back(sc);
  }

  // False detections: unmatched reports, grouped along the track into episodes.
  std::sort(unmatched.begin(), unmatched.end(), [](const Unmatched& a, const Unmatched& b) { return a.chainage_m < b.chainage_m; });
  for (size_t i = 0; i < unmatched.size();) {
    FalseDetection f;
    f.chainage_m = unmatched[i].chainage_m;
    f.t_s = static_cast<double>(unmatched[i].t_ns - h.epoch_ns) * 1e-9;
    size_t j = i;
    double last = unmatched[i].chainage_m;
    while (j < unmatched.size() && unmatched[j].chainage_m - last <= cfg.false_alarm_gap_m) {
      last = unmatched[j].chainage_m;
      f.max_risk = std::max(f.max_risk, unmatched[j].risk);
      ++f.reports;
      ++j;
    }
    if (f.max_risk >= tg::obstacle::RISK_WARNING) ++out.false_alarms;
    out.false_detections.push_back(f);
    i = j;
  }

  // The requirement table.
  auto detection_row = [&](const std::string& kind, const std::string& requirement) {
    int n = 0, k = 0;
    std::vector<double> first;
    for (const auto& s : out.obstacles) {
      if (s.kind != kind || !s.expected_detection) continue;
      ++n;
      if (s.detected) ++k, first.push_back(s.first_detection_m);
    }
    std::string measured = count(k, n) + " detected in the zone";
    if (!first.empty()) measured += fmt(", first at %.1f m ahead (median)", median(first));
    out.rows.push_back({requirement, measured, n == 0 ? "n/a" : yes_no(k == n)});
  };
  detection_row("raised_object", "raised objects >= 5 mm wide, >= 60 mm high: detected 3-20 m ahead");
  detection_row("cable", "special cables >= 5 mm: detected 3-20 m ahead");
  {
    int n = 0, k = 0;
    std::vector<double> first;
    for (const auto& s : out.obstacles) {
      if (!s.expected_warning || s.kind == "raised_object" || s.kind == "cable") continue;
      ++n;
      if (s.warned) ++k, first.push_back(s.first_warning_m);
    }
    std::string measured = count(k, n) + " warned 3-20 m ahead";
    if (!first.empty()) measured += fmt(", first at %.1f m (median)", median(first));
    out.rows.push_back({"anchor sections, catenary frames, cross-section changes: warned when intruding >= 20 mm, 3-20 m ahead", measured,
                        n == 0 ? "n/a" : yes_no(k == n)});
  }
  {
    int n = 0, k = 0;
    for (const auto& s : out.obstacles) {
      if (!s.expected_warning || !(s.kind == "raised_object" || s.kind == "cable")) continue;
      ++n;
      k += s.warned;
    }
    out.rows.push_back({"raised objects, cables intruding >= 20 mm: warned 3-20 m ahead", count(k, n) + " warned", n == 0 ? "n/a" : yes_no(k == n)});
  }
  {
    int n = 0, k = 0;
    double lo = INFINITY, hi = -INFINITY;
    for (const auto& s : out.obstacles) {
      if (!s.expected_detection) continue;
      ++n;
      if (!s.detected) continue;
      ++k;
      const auto& t = truth.obstacles.at(s.id);
      lo = std::min(lo, t.angle_min_deg);
      hi = std::max(hi, t.angle_max_deg);
    }
    const double arc = k > 0 && h.width_max_deg > h.width_min_deg ? (hi - lo) / (h.width_max_deg - h.width_min_deg) * h.width_arc_m : 0.0;
    out.rows.push_back({"detection width 5 m (3 GPRs)",
                        fmt("antennas span %.1f m of arch; ", h.width_arc_m) + count(k, n) + " objects in it detected" +
                            (k > 1 ? fmt(", detected ones spread over %.1f m", arc) : std::string()),
                        n == 0 ? "n/a" : yes_no(k == n && h.width_arc_m >= 5.0 - 0.05)});
  }
  std::vector<double> pos_all, vol_all, clr_all, clr_now_all, cls_all;
  // The same by the reports' points: a share that does not change with how the system groups what it
  // saw (a change of cross-section as hundreds of patches a cycle, or as one obstacle of all of them).
  double cls_points = 0, cls_points_right = 0;
  for (const auto& [id, ms] : matched) {
    auto sc = scores.find(id);
    if (sc == scores.end()) continue;
    const auto& t = truth.obstacles.at(id);
    for (const auto& c : cycle_clearances(ms, h)) {
      clr_all.push_back(c.error_m);
      clr_now_all.push_back(c.error_now_m);
    }
    for (const auto& m : ms) {
      if (!counted(m, h)) continue;
      if (t.compact && !t.recess) {
        const Eigen::Vector3d c_v(m.report->centroid_mm[0] * 1e-3, m.report->centroid_mm[1] * 1e-3, m.report->centroid_mm[2] * 1e-3);
        pos_all.push_back((c_v - m.truth.centroid_vehicle_m).norm());
        if (t.volume_m3 > 0) vol_all.push_back((m.report->volume_cm3 * 1e-6 - t.volume_m3) / t.volume_m3);
      }
      cls_all.push_back(m.report->obstacle_class == t.obstacle_class ? 1.0 : 0.0);
      cls_points += m.report->points;
      if (m.report->obstacle_class == t.obstacle_class) cls_points_right += m.report->points;
    }
  }
  out.rows.push_back({"position error <= 5 cm",
                      pos_all.empty() ? "no reports of compact obstacles"
                                      : fmt("median %.1f cm, 95 %% %.1f cm, max %.1f cm", 100 * median(pos_all), 100 * percentile(pos_all, 0.95),
                                            100 * percentile(pos_all, 1.0)) +
                                            " over " + std::to_string(pos_all.size()) + " reports",
                      pos_all.empty() ? "n/a" : yes_no(percentile(pos_all, 0.95) <= cfg.position_tolerance_m)});
  out.rows.push_back({"volume error <= 5 %",
                      vol_all.empty() ? "no reports of compact obstacles"
                                      : fmt("median |error| %.0f %%, 95 %% %.0f %%", 100 * median(absolute(vol_all)),
                                            100 * percentile(absolute(vol_all), 0.95)) +
                                            fmt(" (median signed %+.0f %%)", 100 * median(vol_all)),
                      vol_all.empty() ? "n/a" : yes_no(percentile(absolute(vol_all), 0.95) <= cfg.volume_tolerance)});
  {
    const double mean_abs = mean(absolute(clr_all));
    out.rows.push_back({"avoidance (clearance) error 1-2 cm (reference result)",
                        clr_all.empty() ? "no reports in the zone"
                                        : fmt("mean |error| %.1f cm, 95 %% %.1f cm", 100 * mean_abs, 100 * percentile(absolute(clr_all), 0.95)) +
                                              fmt(", median signed %+.1f cm (arm at its working position); at the arm's pose mean |error| %.1f cm",
                                                  100 * median(clr_all), 100 * mean(absolute(clr_now_all))),
                        clr_all.empty() ? "n/a" : yes_no(mean_abs <= cfg.avoidance_error_m)});
  }
  {
    double least = INFINITY;
    int passed = 0;
    for (const auto& s : out.obstacles) {
      if (std::isnan(s.min_clearance_arm_m)) continue;
      ++passed;
      least = std::min(least, s.min_clearance_arm_m);
    }
    out.rows.push_back({"no collision: arm + GPR never touch an obstacle",
                        passed ? fmt("least true clearance alongside the arm %.0f mm", least * 1000) + " (" + std::to_string(passed) + " obstacles passed)"
                               : "no obstacle passed",
                        passed ? yes_no(least >= 0) : "n/a"});
    out.rows.push_back({"safety margin 3 cm kept around arm + GPR", passed ? fmt("least %.0f mm", least * 1000) : "no obstacle passed",
                        passed ? yes_no(least >= h.margin_m - 1e-9) : "n/a"});
  }
  {
    std::vector<double> delays;
    int n = 0, k = 0;
    for (const auto& s : out.obstacles) {
      if (!s.expected_warning) continue;
      ++n;
      if (s.warned) ++k, delays.push_back(s.warning_delay_s);
    }
    const double v = std::abs(motion.velocity_at(t_first + (t_last - t_first) / 2));
    std::string measured = delays.empty() ? "no warnings" : fmt("delay from entering the 20 m zone: median %.2f s, max %.2f s", median(delays), percentile(delays, 1.0));
    if (v > 0.01) measured += fmt(" (the zone lasts %.1f s at %.1f km/h)", (h.zone_far_m - h.zone_near_m) / v, v * 3.6);
    out.rows.push_back({"warning while 3-20 m ahead (time to warn)", measured, n == 0 ? "n/a" : yes_no(k == n)});
  }
  {
    const double per_km = out.km > 0 ? out.false_alarms / out.km : NAN;
    out.rows.push_back({"false alarms (warnings with no obstacle): project target <= 1 per km",
                        out.km > 0 ? fmt("%.2f per km (%.0f over %.3f km)", per_km, static_cast<double>(out.false_alarms), out.km) +
                                         fmt("; %.2f false detections per km at any risk", static_cast<double>(out.false_detections.size()) / out.km)
                                   : "no distance travelled",
                        out.km > 0 ? yes_no(per_km <= cfg.false_alarms_per_km) : "n/a"});
  }
  {
    int n = 0, k = 0;
    for (const auto& s : out.obstacles) {
      if (!s.expected_detection || s.width_m > cfg.smallest_width_m + 5e-4) continue;
      ++n;
      k += s.detected;
    }
    out.rows.push_back({"0.5 cm objects detected (reference result)", count(k, n) + " objects <= 6 mm wide detected", n == 0 ? "n/a" : yes_no(k == n)});
  }
  out.rows.push_back({"obstacle class (feature extraction)",
                      cls_all.empty() ? "no reports"
                                      : fmt("%.0f %% of matched reports carry the true class", 100 * mean(cls_all)) +
                                            (cls_points > 0 ? fmt(" (%.0f %% of their points)", 100 * cls_points_right / cls_points) : std::string()),
                      "n/a"});
  return out;
}

}  // namespace tg::eval
