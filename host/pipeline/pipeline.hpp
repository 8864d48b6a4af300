// The host pipeline of one cycle, in the order of ARCHITECTURE.md: ROI -> ego-motion -> dense map ->
// envelope sweep -> spatial filter -> clustering -> features -> tracking -> decision.
#pragma once

#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "host/decision/decision.hpp"
#include "host/densify/dense_window.hpp"
#include "host/ego_motion/ego_motion.hpp"
#include "host/envelope/sweep.hpp"
#include "host/features/obstacle.hpp"
#include "host/ingest/frame_assembler.hpp"
#include "host/pipeline/detect.hpp"
#include "host/roi/roi_filter.hpp"
#include "host/tracking/tracker.hpp"

namespace tg::pipeline {

struct PipelineConfig {
  roi::RoiConfig roi;
  envelope::EnvelopeConfig envelope;
  decision::DecisionConfig decision;
  std::map<std::string, int> head_end;  // head id -> +1 (end A, looks forward) or -1 (end B)
  DetectionConfig detection;            // spatial filter, clustering, features
  tracking::TrackerConfig tracking;
  double track_curvature_per_m = 0.0;   // the track's curvature when the input gives none (track.curvature_per_m)
  ego::EgoMotionConfig ego_motion;
  densify::WindowConfig window;
};

struct CycleInput {
  std::vector<const ingest::AssembledFrame*> frames;  // latest frame of each head
  decision::Motion motion;                            // at time_ns
  std::array<int32_t, 4> retraction_mm{};             // reported by the arm controller
  int64_t time_ns = 0;                                // cycle time: newest frame's end
  // Curvature of the track at the vehicle (1/m, > 0 curving left towards end A): the envelope is swept
  // along it. Neither CAN odometry nor the registration gives a trustworthy one today, so it is an
  // input: the line's alignment (the simulator's, or a survey by chainage); NaN: the configured value.
  double track_curvature_per_m = std::numeric_limits<double>::quiet_NaN();
  // false: an instant of a backlog that a newer one follows (a host that has fallen behind). It is
  // registered and enters the dense window (no evidence is lost), but risk detection and the decision
  // run on the newest instant only: a command made from an older one would be stale before it is sent.
  bool detect = true;
};

struct CycleOutput {
  int64_t time_ns = 0;
  // PTP time of the vehicle frame the obstacles' positions are in: the last accepted scan's, earlier
  // than time_ns when this cycle's scan was refused (out of order, registration distrusted).
  int64_t map_time_ns = 0;
  int direction = 0;
  int map_points = 0;
  int map_frames = 0;
  double margin_m = 0;                        // safety margin the clearances were judged against
  std::vector<features::Obstacle> obstacles;  // most urgent first
  decision::Command command;
  roi::RoiCounters roi;
  ego::EgoMotionSummary ego;                  // this cycle's ego-motion (published per frame)
  double curvature_per_m = 0;                 // the envelope was swept along this curvature
  envelope::SweepCounters sweep;              // risk detection's counts
  int64_t candidate_points = 0;
  int clusters = 0;
  // Why this cycle's input cannot be trusted (arm state out of range, dense map with NaNs): the caller
  // commands the fail-safe. "" when it can.
  std::string problem;
};

class Pipeline {
 public:
  explicit Pipeline(PipelineConfig config);
  CycleOutput process(const CycleInput& input);
  const PipelineConfig& config() const { return config_; }
  // The dense map of the last cycle: the last N frames in the vehicle frame at the ego-motion's time.
  const std::vector<densify::DensePoint>& dense_map() const { return dense_; }

 private:
  PipelineConfig config_;
  envelope::SweptEnvelope envelope_;  // working position (avoidance) and reported pose (clearance now)
  DetectionWorkspace detection_ws_;
  tracking::Tracker tracker_;
  decision::Decision decision_;
  ego::EgoMotion ego_;
  densify::DenseWindow window_;
  std::vector<densify::DensePoint> dense_;
  // Approach-long evidence: the zone from the leading face to window.evidence_far_m ahead selects what
  // of a leaving frame is kept (the detection zone's points of later cycles and their lining).
  std::optional<envelope::SweptEnvelope> evidence_envelope_;
  std::vector<envelope::ZonePoint> evidence_zone_, evidence_corridor_;
  std::vector<uint32_t> evidence_indices_;
  std::map<std::string, std::pair<int64_t, int64_t>> consumed_;  // head -> (boot, last frame id used)
};

}  // namespace tg::pipeline
