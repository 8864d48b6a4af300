#include "host/pipeline/pipeline.hpp"

#include <algorithm>
#include <limits>

namespace tg::pipeline {
namespace {

struct Candidate {
  Eigen::Vector3d p_m;     // vehicle frame at the cycle time
  double clearance_m;      // to the envelope at the working position
  double clearance_now_m;  // to the envelope at the current pose
  int actuator;
};

// The k-th smallest value, not the smallest: one noisy point must not set the command.
double robust_min(std::vector<double>& v, int rank) {
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(std::max(0, rank)));
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  return v[k];
}

// Groups one actuator's candidate points into obstacles separated by along-track gaps.
void group(std::vector<Candidate>& c, double gap_m, int robust_rank, const envelope::ArmEnvelope& env, const decision::Motion& motion,
           int direction, std::vector<features::Obstacle>& out) {
  std::sort(c.begin(), c.end(), [](const Candidate& a, const Candidate& b) { return a.p_m.x() < b.p_m.x(); });
  size_t start = 0;
  for (size_t i = 1; i <= c.size(); ++i) {
    if (i < c.size() && c[i].p_m.x() - c[i - 1].p_m.x() <= gap_m) continue;
    features::Obstacle o;
    o.actuator = c[start].actuator;
    o.points = static_cast<int>(i - start);
    o.min_m = o.max_m = c[start].p_m;
    std::vector<double> working, now;
    for (size_t k = start; k < i; ++k) {
      o.centroid_m += c[k].p_m;
      o.min_m = o.min_m.cwiseMin(c[k].p_m);
      o.max_m = o.max_m.cwiseMax(c[k].p_m);
      working.push_back(c[k].clearance_m);
      now.push_back(c[k].clearance_now_m);
    }
    o.clearance_m = robust_min(working, robust_rank);
    o.clearance_now_m = robust_min(now, robust_rank);
    o.centroid_m /= o.points;
    o.distance_ahead_m = direction > 0 ? env.distance_ahead_m(o.min_m.x(), 1) : env.distance_ahead_m(o.max_m.x(), -1);
    o.chainage_near_m = motion.chainage_m + o.min_m.x();
    o.chainage_far_m = motion.chainage_m + o.max_m.x();
    out.push_back(o);
    start = i;
  }
}

}  // namespace

Pipeline::Pipeline(PipelineConfig config)
    : config_(std::move(config)),
      envelope_(config_.envelope),
      working_envelope_(config_.envelope),
      decision_(config_.decision, config_.envelope) {}

CycleOutput Pipeline::process(const CycleInput& in) {
  CycleOutput out;
  out.time_ns = in.time_ns;
  out.direction = in.motion.valid ? in.motion.direction : 0;
  out.margin_m = config_.envelope.margin_m;
  envelope_.set_retraction_mm(in.retraction_mm);
  const auto& env = config_.envelope;
  const double speed = in.motion.valid ? in.motion.speed_m_s : 0.0;

  std::vector<std::vector<Candidate>> per_actuator(env.actuators.size());
  for (const auto* f : in.frames) {
    auto end = config_.head_end.find(f->head_id);
    if (end == config_.head_end.end()) continue;
    // Only the leading end's heads look ahead of the arm; at standstill both ends are watched.
    if (out.direction != 0 && end->second != out.direction) continue;
    ++out.map_frames;
    const Eigen::Isometry3f veh_from_lidar = f->vehicle_from_lidar.cast<float>();
    for (const auto& pt : f->points) {
      const Eigen::Vector3f pv = veh_from_lidar * pt.xyz_m;
      if (!roi::keep_point(config_.roi, pt.xyz_m, pv, pt.tag, out.roi)) continue;
      ++out.map_points;
      // Move the point to where it is seen from the vehicle at the cycle time (the train moved on).
      const double dt_s = static_cast<double>(in.time_ns - (f->start_ns + pt.time_offset_ns)) * 1e-9;
      Eigen::Vector3d p = pv.cast<double>();
      p.x() -= in.motion.direction * speed * dt_s;
      const int dir = end->second;
      const double ahead = envelope_.distance_ahead_m(p.x(), dir);
      if (ahead < env.zone_near_m || ahead > env.zone_far_m) continue;
      const auto c = working_envelope_.clearance({p.y(), p.z()});
      if (c.plain_m > env.monitor_band_m) continue;
      const double now = envelope_.clearance({p.y(), p.z()}).plain_m;
      per_actuator[static_cast<size_t>(c.actuator)].push_back({p, c.plain_m, now, c.actuator});
    }
  }
  for (auto& c : per_actuator) group(c, config_.group_gap_m, config_.decision.min_points - 1, envelope_, in.motion, out.direction >= 0 ? 1 : -1, out.obstacles);
  out.command = decision_.update(out.obstacles, in.motion, in.time_ns);
  return out;
}

}  // namespace tg::pipeline
