// The ground-truth file of a run (JSON lines, written by tg-sim-truth, read by tg-eval): a header
// (scenario, epoch, motion, alignment, envelope zone and detection width), each obstacle once with
// its exact geometry and static truth when the train first comes near it, then one line per truth
// sample, and an end line. Self-contained: scoring needs nothing else of the simulated world.
#pragma once

#include <tg/sim_truth.hpp>

#include <nlohmann/json_fwd.hpp>

#include <map>
#include <string>
#include <vector>

#include "firmware/sim/motion.hpp"
#include "host/tools/eval/truth.hpp"

namespace tg::eval {

struct TruthHeader {
  std::string scenario;
  int64_t epoch_ns = 0;
  double time_scale = 1;
  double curvature_per_m = 0;        // the alignment
  double start_chainage_m = 0, speed_m_s = 0;
  int direction = 1;
  std::vector<sim::SpeedStep> profile;
  double zone_near_m = 3, zone_far_m = 20, margin_m = 0.03, arm_front_x_m = 0.75, arm_rear_x_m = -0.75;
  double width_min_deg = 0, width_max_deg = 0, width_arc_m = 0;  // the antennas' detection width
  double rate_hz = 20;
  sim::ConstantSpeedMotion motion() const;  // the run's exact motion, rebuilt
};

struct TruthRecord {
  TruthHeader header;
  std::map<int32_t, TruthObstacle> obstacles;  // static truth (no surface points)
  std::vector<TruthSample> samples;            // in time order
  bool ended = false;                          // the end line was seen (the writer stopped cleanly)
};

// The header of a run's truth as the model sees it: motion, curvature, zone, margin, detection width.
TruthHeader make_header(const TruthModel& model, const std::string& scenario, double rate_hz);
nlohmann::json header_json(const TruthHeader& h);
nlohmann::json obstacle_json(const TruthObstacle& o);
nlohmann::json sample_json(const TruthSample& s);
// Reads a truth file; a malformed line is a std::runtime_error naming the file and line.
TruthRecord read_truth_file(const std::string& path);

// The LCM message of a sample (at most sim_truth::MAX_OBSTACLES, nearest first).
tg::sim_truth to_message(const TruthSample& s, const std::map<int32_t, int8_t>& class_of);

}  // namespace tg::eval
