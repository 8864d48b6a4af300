// The scorer's core: the system's outputs of a run (TG_OBSTACLES, TG_RISK) against its ground truth
// (truth_file.hpp). Every reported obstacle is matched to the true obstacle whose geometry its
// centroid lies on (within match_radius_m); per true obstacle: detected or missed, first detection
// and warning distance, the delay from entering the 20 m zone to the warning, position, size,
// volume, clearance and class errors, and the true clearance the arm kept when it passed; reports
// that match nothing are false detections (false alarms when they warned). The requirement table is
// built from these. Pure.
#pragma once

#include <tg/obstacle_list.hpp>
#include <tg/risk_decision.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "host/tools/eval/truth_file.hpp"

namespace tg::eval {

struct SystemRun {
  std::vector<tg::obstacle_list> lists;  // TG_OBSTACLES
  std::vector<tg::risk_decision> risks;  // TG_RISK
};

struct EvalConfig {
  double match_radius_m = 0.30;          // a report this close to an obstacle's geometry is that obstacle
  int min_reports = 2;                   // reports (cycles) it takes to call an obstacle detected: one could be chance
  double false_alarm_gap_m = 1.0;        // unmatched reports closer than this along the track are one episode
  double min_height_m = 0.060;           // raised objects and cables the requirement covers: this high ...
  double min_width_m = 0.005;            // ... and this wide
  double intrusion_m = 0.020;            // intrusion into the inflated envelope that must be warned
  double position_tolerance_m = 0.05;
  double volume_tolerance = 0.05;
  double avoidance_error_m = 0.02;       // reference system: 1-2 cm
  double false_alarms_per_km = 1.0;      // the project's target (the requirement gives no figure)
  double smallest_width_m = 0.006;       // the reference's "0.5 cm objects": width at most this
};

struct ObstacleScore {
  int32_t id = 0;
  std::string kind;
  int8_t obstacle_class = 0;
  double chainage_m = 0;                // of its centroid
  double width_m = 0, protrusion_m = 0, clearance_working_m = 0, volume_m3 = 0;
  bool in_detection_width = false, compact = false, recess = false;
  bool expected_detection = false;      // a raised object or cable the requirement covers
  bool expected_warning = false;        // intrudes into the inflated envelope by at least intrusion_m, and that
                                        // part came within the zone's far edge
  int64_t entered_zone_ns = 0;          // when the part that matters came within the zone's far edge (for one that must
                                        // be warned: its intruding part; else its nearest point)
  int reports = 0;                      // reports matched to it while it was in the zone
  bool detected = false;                // reported in min_reports cycles while at least the zone's near edge ahead
  double first_detection_m = NAN;       // how far ahead the reported part was when first reported
  bool warned = false;                  // reported at WARNING or above while its intruding part was >= the near edge ahead
  double first_warning_m = NAN;         // how far ahead that part was then
  double warning_delay_s = NAN;         // from entering the zone to the first warning
  double position_error_m = NAN;        // medians over its reports (compact: centroid; else distance to its geometry)
  double size_error_m = NAN;            // compact only: largest edge-length difference
  double volume_error = NAN;            // compact only: (reported - true) / true
  double clearance_error_m = NAN;       // per cycle: least reported clearance of its parts - true least clearance in the zone
  double class_accuracy = NAN;          // share of its reports with the right class
  double min_clearance_arm_m = NAN;     // true clearance of the arm when alongside it (negative: hit)
};

struct FalseDetection {
  double chainage_m = 0;
  double t_s = 0;                       // simulated seconds after the epoch
  int reports = 0;
  int8_t max_risk = 0;
};

struct RequirementRow {
  std::string requirement, measured, pass;  // pass: "yes", "no" or "n/a"
};

struct PlotPoint {  // one report, for the plot and the JSON report
  double chainage_m, distance_ahead_m, clearance_m;
  int8_t risk;
  bool matched;
  double t_s;                     // simulated seconds after the epoch
  Eigen::Vector3d track_m;        // its centroid in track coordinates
  int32_t nearest_id;             // the obstacle whose geometry is nearest, 0 if none within 2 m along the track
  double nearest_m;               // how far its centroid is from that geometry
};

struct Score {
  std::string scenario;
  int64_t cycles = 0;
  double km = 0;                        // distance travelled
  double chainage_from_m = 0, chainage_to_m = 0;
  double duration_s = 0;                // simulated
  std::vector<ObstacleScore> obstacles;  // every obstacle that entered the zone
  std::vector<FalseDetection> false_detections;  // episodes of unmatched reports at NOTICE or above
  int false_alarms = 0;                 // false detections that warned
  std::vector<RequirementRow> rows;
  std::vector<PlotPoint> points;
  std::vector<std::pair<double, double>> arm_clearance;  // (vehicle chainage, least true clearance alongside the arm)
};

Score score(const TruthRecord& truth, const SystemRun& run, const EvalConfig& config = {});

}  // namespace tg::eval
