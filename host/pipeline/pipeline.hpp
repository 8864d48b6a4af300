// The host pipeline of one cycle, in the order of ARCHITECTURE.md. This first version is deliberately
// simple (one frame per head, no registration, points grouped per actuator along the track); the
// densification and risk-detection stages replace its steps one by one behind the same interface.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "host/decision/decision.hpp"
#include "host/densify/dense_window.hpp"
#include "host/ego_motion/ego_motion.hpp"
#include "host/envelope/arm_envelope.hpp"
#include "host/features/obstacle.hpp"
#include "host/ingest/frame_assembler.hpp"
#include "host/roi/roi_filter.hpp"

namespace tg::pipeline {

struct PipelineConfig {
  roi::RoiConfig roi;
  envelope::EnvelopeConfig envelope;
  decision::DecisionConfig decision;
  std::map<std::string, int> head_end;  // head id -> +1 (end A, looks forward) or -1 (end B)
  double group_gap_m = 0.3;             // along-track gap that separates two obstacles of one actuator
  ego::EgoMotionConfig ego_motion;
  densify::WindowConfig window;
};

struct CycleInput {
  std::vector<const ingest::AssembledFrame*> frames;  // latest frame of each head
  decision::Motion motion;                            // at time_ns
  std::array<int32_t, 4> retraction_mm{};             // reported by the arm controller
  int64_t time_ns = 0;                                // cycle time: newest frame's end
};

struct CycleOutput {
  int64_t time_ns = 0;
  int direction = 0;
  int map_points = 0;
  int map_frames = 0;
  double margin_m = 0;                        // safety margin the clearances were judged against
  std::vector<features::Obstacle> obstacles;  // most urgent first
  decision::Command command;
  roi::RoiCounters roi;
  ego::EgoMotionSummary ego;                  // this cycle's ego-motion (published per frame)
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
  envelope::ArmEnvelope envelope_;          // posed at the arm's reported retraction
  envelope::ArmEnvelope working_envelope_;  // at the working position: what avoidance is computed from
  decision::Decision decision_;
  ego::EgoMotion ego_;
  densify::DenseWindow window_;
  std::vector<densify::DensePoint> dense_;
  std::map<std::string, std::pair<int64_t, int64_t>> consumed_;  // head -> (boot, last frame id used)
};

}  // namespace tg::pipeline
