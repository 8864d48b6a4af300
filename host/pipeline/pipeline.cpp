#include "host/pipeline/pipeline.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tg::pipeline {
namespace {

// The envelope watches the corridors the actuators can retract through.
envelope::EnvelopeConfig with_corridors(envelope::EnvelopeConfig e, const decision::DecisionConfig& d) {
  e.corridor_travel_m = d.max_retraction_mm * 1e-3;
  return e;
}

}  // namespace

Pipeline::Pipeline(PipelineConfig config)
    : config_(std::move(config)),
      envelope_(with_corridors(config_.envelope, config_.decision)),
      tracker_(config_.tracking),
      decision_(config_.decision, config_.envelope),
      ego_(config_.ego_motion),
      window_(config_.window) {
  if (config_.window.approach_evidence) {
    envelope::EnvelopeConfig e = with_corridors(config_.envelope, config_.decision);
    e.zone_near_m = 0.0;
    e.zone_far_m = std::max(config_.window.evidence_far_m, e.zone_far_m);
    evidence_envelope_.emplace(e);
  }
}

CycleOutput Pipeline::process(const CycleInput& in) {
  CycleOutput out;
  out.time_ns = in.time_ns;
  out.direction = in.motion.valid ? in.motion.direction : 0;
  out.margin_m = config_.envelope.margin_m;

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
  out.map_time_ns = ego_.time_ns();
  out.map_frames = window_.frames();
  if (!in.detect && !evidence_envelope_) return out;  // catching up: the dense map is built for the newest
  window_.dense_map(ego_.world_from_vehicle(), ego_.time_ns(), dense_);

  out.map_points = static_cast<int>(dense_.size());

  // 4. Envelope: posed by the arm's reported state, which must be within the actuators' range.
  if (auto problem = envelope::retraction_problem(in.retraction_mm, config_.envelope.actuators.size(),
                                                  config_.decision.max_retraction_mm)) {
    out.problem = *problem;
    return out;
  }
  envelope_.set_reported_retraction_mm(in.retraction_mm);
  out.curvature_per_m = std::isfinite(in.track_curvature_per_m) ? in.track_curvature_per_m : config_.track_curvature_per_m;
  // The map is in the vehicle frame of the last accepted scan; its chainage is the odometry's then.
  const double map_age_s = static_cast<double>(in.time_ns - ego_.time_ns()) * 1e-9;
  const double map_chainage_m = in.motion.chainage_m - in.motion.direction * in.motion.speed_m_s * map_age_s;
  // Approach-long evidence: what of the frame about to leave the window lies near the envelope ahead
  // stays in the map (track-fixed) until it is too old.
  if (evidence_envelope_) {
    const auto [first, last] = window_.leaving_range();
    if (first < last) {
      evidence_zone_.clear();
      evidence_corridor_.clear();
      const double watch_m = watch_distance_m(config_.envelope, config_.detection);
      const std::span<const densify::DensePoint> leaving(dense_.data() + first, last - first);
      evidence_envelope_->sweep(leaving, {out.direction, out.curvature_per_m}, watch_m, 0.0, evidence_zone_, &evidence_corridor_,
                                config_.detection.threads);
      evidence_indices_.clear();
      for (const auto* zone : {&evidence_zone_, &evidence_corridor_})
        for (const auto& z : *zone) evidence_indices_.push_back(static_cast<uint32_t>(first + z.index));
      window_.keep_evidence(dense_, evidence_indices_, ego_.world_from_vehicle());
    }
  }
  if (!in.detect) return out;
  // 5-8. Envelope swept along the path ahead (both ends at standstill) -> spatial filter -> clustering
  // -> features.
  Detection detection = detect_obstacles(dense_, envelope_, {out.direction, out.curvature_per_m}, map_chainage_m,
                                         config_.detection, detection_ws_);
  out.sweep = detection.sweep;
  out.candidate_points = static_cast<int64_t>(detection.filter.candidates.size());
  out.clusters = detection.clusters;
  if (!detection.problem.empty()) {
    out.problem = detection.problem;
    return out;
  }
  // 9. Tracking: stable ids, 3 s clearance statistics.
  out.obstacles = std::move(detection.obstacles);
  tracker_.update(out.obstacles, in.time_ns);
  // 10. Decision: risk levels, the retraction that restores clearance + margin, held until passed.
  decision_.set_reported_retraction_mm(in.retraction_mm);
  out.command = decision_.update(out.obstacles, in.motion, in.time_ns, detection.blockers);
  return out;
}

}  // namespace tg::pipeline
