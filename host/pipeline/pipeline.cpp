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
      decision_(config_.decision, config_.envelope),
      ego_(config_.ego_motion),
      window_(config_.window) {}

CycleOutput Pipeline::process(const CycleInput& in) {
  CycleOutput out;
  out.time_ns = in.time_ns;
  out.direction = in.motion.valid ? in.motion.direction : 0;
  out.margin_m = config_.envelope.margin_m;
  envelope_.set_retraction_mm(in.retraction_mm);
  const auto& env = config_.envelope;

  // 1. ROI filter, every head into one scan in the vehicle frame: one ego-motion for all heads.
  ego::Scan scan;
  scan.time_ns = in.time_ns;
  densify::FramePoints attributes;
  for (const auto* f : in.frames) {
    auto end = config_.head_end.find(f->head_id);
    if (end == config_.head_end.end()) continue;
    // A frame joins one cycle only: later cycles pair it again, and the window must not hold it twice.
    const auto seen = consumed_.find(f->head_id);
    if (seen != consumed_.end() && seen->second.first == f->head_boot_ns && seen->second.second >= f->frame_id) continue;
    consumed_[f->head_id] = {f->head_boot_ns, f->frame_id};
    const Eigen::Isometry3f veh_from_lidar = f->vehicle_from_lidar.cast<float>();
    for (const auto& pt : f->points) {
      const Eigen::Vector3f pv = veh_from_lidar * pt.xyz_m;
      if (!roi::keep_point(config_.roi, pt.xyz_m, pv, pt.tag, out.roi)) continue;
      scan.points_m.push_back(pv.cast<double>());
      scan.dt_ns.push_back(static_cast<int32_t>(f->start_ns + pt.time_offset_ns - in.time_ns));
      attributes.reflectivity.push_back(pt.reflectivity);
      attributes.tag.push_back(pt.tag);
      attributes.head_end.push_back(static_cast<int8_t>(end->second));
    }
  }
  // 2. Ego-motion: the odometry prior refined by registration to the local map.
  ego::EgoMotionResult motion = ego_.update(std::move(scan), in.motion);
  out.ego = ego::summarise(motion);
  // 3. Densify: the last N frames at full resolution, deskewed, in the current vehicle frame. A
  // rejected scan leaves the window as it was (the map is then the last accepted one's).
  if (ego::accepted(motion.status)) {
    attributes.time_ns = motion.time_ns;
    attributes.world_from_vehicle = motion.world_from_vehicle;
    attributes.xyz_m = std::move(motion.deskewed_m);
    window_.insert(attributes);
  }
  window_.dense_map(ego_.world_from_vehicle(), ego_.time_ns(), dense_);
  out.map_frames = window_.frames();

  // 4. Envelope: the dense map's points seen by the leading end (both ends at standstill).
  std::vector<std::vector<Candidate>> per_actuator(env.actuators.size());
  for (const auto& dp : dense_) {
    if (out.direction != 0 && dp.head_end != out.direction) continue;
    ++out.map_points;
    const Eigen::Vector3d p = dp.xyz_m.cast<double>();
    const int dir = dp.head_end;
    const double ahead = envelope_.distance_ahead_m(p.x(), dir);
    if (ahead < env.zone_near_m || ahead > env.zone_far_m) continue;
    const auto c = working_envelope_.clearance({p.y(), p.z()});
    if (c.plain_m > env.monitor_band_m) continue;
    const double now = envelope_.clearance({p.y(), p.z()}).plain_m;
    per_actuator[static_cast<size_t>(c.actuator)].push_back({p, c.plain_m, now, c.actuator});
  }
  for (auto& c : per_actuator) group(c, config_.group_gap_m, config_.decision.min_points - 1, envelope_, in.motion, out.direction >= 0 ? 1 : -1, out.obstacles);
  out.command = decision_.update(out.obstacles, in.motion, in.time_ns);
  return out;
}

}  // namespace tg::pipeline
