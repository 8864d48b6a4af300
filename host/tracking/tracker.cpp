#include "host/tracking/tracker.hpp"

#include <tg/obstacle.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/config.hpp"

namespace tg::tracking {
namespace {

double gap(double a_lo, double a_hi, double b_lo, double b_hi) { return std::max({0.0, a_lo - b_hi, b_lo - a_hi}); }

}  // namespace

TrackerConfig parse_tracker_config(config::Node& n) {
  TrackerConfig c;
  c.gate_m = n.number("gate_m", {0, 5, "m"}, c.gate_m);
  c.window_s = n.number("window_s", {0.1, 60, "s"}, c.window_s);
  c.max_coast_s = n.number("max_coast_s", {0, 60, "s"}, c.max_coast_s);
  c.clearance_hold_s = n.number("clearance_hold_s", {0, 10, "s"}, c.clearance_hold_s);
  if (c.clearance_hold_s > c.window_s) {
    throw config::Error(n.key_path("clearance_hold_s"), std::to_string(c.clearance_hold_s), "at most window_s (" + std::to_string(c.window_s) + " s)");
  }
  n.finish();
  return c;
}

Tracker::Tracker(TrackerConfig config) : config_(config) {}

void Tracker::update(std::vector<features::Obstacle>& obstacles, int64_t time_ns) {
  const int64_t window_ns = static_cast<int64_t>(config_.window_s * 1e9);
  const int64_t coast_ns = static_cast<int64_t>(config_.max_coast_s * 1e9);
  const int64_t hold_ns = static_cast<int64_t>(config_.clearance_hold_s * 1e9);
  std::erase_if(tracks_, [&](const Track& t) { return time_ns - t.last_ns > coast_ns || time_ns < t.last_ns - coast_ns; });

  // Track-fixed boxes of the detections.
  struct Box {
    double s_lo, s_hi, y_lo, y_hi, z_lo, z_hi, s_c, y_c, z_c;
  };
  std::vector<Box> boxes;
  for (const auto& o : obstacles) {
    const double hy = 0.5 * (o.max_m.y() - o.min_m.y()), hz = 0.5 * (o.max_m.z() - o.min_m.z());
    boxes.push_back({o.chainage_near_m, o.chainage_far_m, o.lateral_m - hy, o.lateral_m + hy, o.vertical_m - hz,
                     o.vertical_m + hz, 0.5 * (o.chainage_near_m + o.chainage_far_m), o.lateral_m, o.vertical_m});
  }
  // Candidate pairs within the gate, nearest centroid first; each track and detection used once.
  struct Pair {
    double distance;
    size_t track, detection;
  };
  std::vector<Pair> pairs;
  for (size_t t = 0; t < tracks_.size(); ++t) {
    const Track& tr = tracks_[t];
    for (size_t d = 0; d < obstacles.size(); ++d) {
      const Box& b = boxes[d];
      if (obstacles[d].direction != tr.direction) continue;
      const double g = std::max({gap(tr.s_lo, tr.s_hi, b.s_lo, b.s_hi), gap(tr.y_lo, tr.y_hi, b.y_lo, b.y_hi),
                                 gap(tr.z_lo, tr.z_hi, b.z_lo, b.z_hi)});
      if (g > config_.gate_m) continue;
      pairs.push_back({std::hypot(tr.s_c - b.s_c, tr.y_c - b.y_c, tr.z_c - b.z_c), t, d});
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.distance < b.distance; });
  std::vector<int> track_of(obstacles.size(), -1);
  std::vector<bool> track_used(tracks_.size(), false);
  for (const auto& p : pairs) {
    if (track_used[p.track] || track_of[p.detection] >= 0) continue;
    track_used[p.track] = true;
    track_of[p.detection] = static_cast<int>(p.track);
  }

  for (size_t d = 0; d < obstacles.size(); ++d) {
    auto& o = obstacles[d];
    const Box& b = boxes[d];
    if (track_of[d] < 0) {
      tracks_.push_back({next_id_++, o.direction, b.s_lo, b.s_hi, b.y_lo, b.y_hi, b.z_lo, b.z_hi, b.s_c, b.y_c, b.z_c,
                         time_ns, {}});
      if (next_id_ == std::numeric_limits<int32_t>::max()) next_id_ = 1;
      track_of[d] = static_cast<int>(tracks_.size() - 1);
    }
    Track& t = tracks_[static_cast<size_t>(track_of[d])];
    // The box follows the newest sighting (more of an object is seen as it nears), the id stays.
    t.s_lo = b.s_lo;
    t.s_hi = b.s_hi;
    t.y_lo = b.y_lo;
    t.y_hi = b.y_hi;
    t.z_lo = b.z_lo;
    t.z_hi = b.z_hi;
    t.s_c = b.s_c;
    t.y_c = b.y_c;
    t.z_c = b.z_c;
    t.last_ns = time_ns;
    t.history.push_back({time_ns, o.clearance_m});
    while (!t.history.empty() && t.history.front().time_ns < time_ns - window_ns) t.history.pop_front();
    double sum = 0, sum2 = 0, held = o.clearance_m;
    for (const auto& s : t.history) {
      sum += s.clearance_m;
      sum2 += s.clearance_m * s.clearance_m;
      if (s.time_ns >= time_ns - hold_ns) held = std::min(held, s.clearance_m);
    }
    const double k = static_cast<double>(t.history.size());
    o.track_id = t.id;
    o.clearance_mean_m = sum / k;
    o.clearance_std_m = k > 1 ? std::sqrt(std::max(0.0, (sum2 - sum * sum / k) / (k - 1))) : 0.0;
    // Not for a cable or a lining patch: seen side-on along its length, or a surface, its least clearance
    // is sampled in every cycle and the hold would only keep its noise's near tail.
    if (o.obstacle_class != tg::obstacle::CLASS_CABLE && o.obstacle_class != tg::obstacle::CLASS_CROSS_SECTION_CHANGE) o.clearance_m = held;
  }
}

}  // namespace tg::tracking
