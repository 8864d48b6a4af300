// The arm decision: from the obstacles of a cycle, the risk level of each and overall, and the
// retraction of each actuator that restores clearance plus the safety margin.
//  - Risk: none (too few points, or clear of the inflated envelope and less proud of the lining than
//    notice_min_height_m, or a track not yet seen in notice_min_sightings cycles), notice (in the
//    monitoring band, clear of the inflated envelope),
//    warning (it reaches into the inflated envelope and the arm can retract in time), alarm (it does
//    and the arm cannot: time to reach at the current speed is below reaction + retraction time, or
//    the retraction needed exceeds the actuator's travel). A tracked obstacle at warning or above
//    drops back only once its inflated clearance exceeds the hysteresis (no flicker on noise).
//  - Retraction: absolute, from the working position, rounded up to whole steps, so that it does not
//    depend on where the arm happens to be while it moves; found by posing the contours against the
//    obstacle's cross-section profile (plan_retraction: the least retraction), which also tells
//    which actuator must move. Where the arm already heads to a pose that clears the obstacle, that
//    pose is its plan (no travel for another branch of the same clearance); where the least
//    retraction cannot be reached from there before the obstacle, the pose reached soonest
//    (quickest_retraction). Each warning obstacle adds a hold on each actuator its plan moves; a
//    hold only grows, and is released once the arm has passed the obstacle (track-fixed, by
//    chainage: the obstacle lies wholly behind the arm's trailing face in the direction of travel)
//    and min_hold_s has elapsed. Holds survive a reversal: the arm must pass the obstacle again.
//    Each actuator takes the largest of its holds, a pose no single plan checked: it is posed against
//    every remembered profile from the arm to the furthest held obstacle and what each hold's plan
//    was made against, and where it does not keep the margin one plan for all of them replaces it
//    (none: everything retracted, alarm).
//  - The way there: the poses the actuators pass through from where the arm is to the command are
//    checked against what is alongside the arm meanwhile; where the way is worse than both ends and
//    than the margin, the actuators that retract move first and those that lower wait (the arm does
//    not lower through a wire or a tube that its retracted antenna passed clear of); where even that
//    is not clear, the alarm.
//  - One decision per direction of travel: the most urgent obstacle ahead of each end.
// Stateful, but time and motion are inputs: replaying the same inputs gives the same commands.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "host/envelope/arm_envelope.hpp"
#include "host/features/obstacle.hpp"

namespace tg::config {
class Node;
}

namespace tg::decision {

struct DecisionConfig {
  int step_mm = 10;                  // commands are rounded up to whole steps
  int max_retraction_mm = 1000;
  double min_hold_s = 1.0;           // a retraction is held at least this long
  double actuator_speed_m_s = 0.10;  // how fast an actuator retracts, for the alarm test
  double reaction_s = 0.30;          // detection-to-motion latency budget
  int min_points = 3;                // fewer points than this are not an obstacle
  double hysteresis_m = 0.005;       // leave warning only above this inflated clearance
  // The retraction restores clearance + margin + this allowance for the error of the measured
  // clearance: the few points of a thin object do not reach its tip (a 10 mm bolt's top was measured
  // 13 mm short at 3 m, the last look), and the reference system's avoidance error is 1-2 cm. What
  // warns is unchanged (an intrusion into the inflated envelope); only how far the arm goes.
  double clearance_allowance_m = 0.0;
  double notice_min_height_m = 0.035;  // clear of the inflated envelope, an obstacle less proud of the
                                       // lining than this is nothing to watch (risk none): the lining's
                                       // own noise makes such clusters, the requirement starts at 60 mm
  // Clear of the inflated envelope, a tracked obstacle is a notice only once seen in this many cycles:
  // lining noise and edge effects make clusters that are seen once (17 of the 18 false detections
  // over 1 km were single reports). An intrusion is acted on at first sight.
  int notice_min_sightings = 2;
  std::string log_path;              // JSON lines of every decision (empty: not logged)
};

DecisionConfig parse_decision_config(config::Node& node);

struct Motion {
  bool valid = false;
  double chainage_m = 0;    // of the vehicle origin at the cycle time
  double speed_m_s = 0;
  int direction = 0;        // +1 end A leads, -1 end B leads, 0 standstill
};

// What the decision made of one obstacle (the inputs the log records with the command).
struct Assessment {
  double inflated_clearance_m = 0;  // clearance to the inflated envelope at the working position
  int32_t needed_mm = 0;            // retraction of its nearest actuator that restores clearance + margin (+ allowance), whole steps
  std::array<int32_t, 4> plan_mm{}; // the retraction of every actuator that clears it (plan_retraction)
  bool clearable = true;            // some retraction within the actuators' travel clears it
  double time_to_reach_s = 0;       // at the current speed (infinite at standstill)
  double time_to_move_s = 0;        // reaction + retraction time
  bool held = false;                // this obstacle holds a retraction
};

struct HoldState {
  int32_t track_id;
  int actuator;
  int32_t target_mm;
  double chainage_lo_m, chainage_hi_m;  // the obstacle's track span
  int64_t not_before_ns;                // min_hold_s after it was last confirmed
  // What the plan that set target_mm was made against (the obstacle and everything remembered near
  // it then). A part seen in one cycle and missed in the next is forgotten by the memory, not by the
  // hold it caused: the combined check plans against it too.
  std::shared_ptr<const std::vector<Eigen::Vector2f>> planned_against;
};

struct Command {
  std::array<int32_t, 4> retraction_mm{};
  int8_t risk_level = 0;                  // overall: the highest obstacle risk
  std::array<int, 2> urgent{-1, -1};      // per direction (0: ahead of end A, 1: of end B): obstacle index, -1 none
  int leading = 0;                        // index into urgent of the leading end (end A at standstill)
  std::vector<Assessment> assessments;    // per obstacle, in the (sorted) obstacle order
  std::vector<HoldState> holds;           // after this cycle
  std::string reason;                     // one line for the operator
  int urgent_index() const { return urgent[static_cast<size_t>(leading)]; }
};

// The smallest retraction (arm first held at 0, then raised in steps until the antennas can clear it)
// that puts every profile point at least margin outside every actuator's contour. The arm carries the
// antennas; each antenna then moves along its own direction. Retracting does not clear everything:
// an obstacle beside or below an antenna (a cantilever's drop tube) stays in its way, and then only
// the arm, or nothing, helps; plan.feasible says which.
struct Plan {
  std::array<int32_t, 4> retraction_mm{};
  bool feasible = false;
};
// Least signed distance of a profile to every actuator's contour posed by these retractions (the
// arm's moves the antennas with it).
double pose_clearance(const std::vector<Eigen::Vector2f>& profile_yz_m, const envelope::EnvelopeConfig& envelope,
                      const std::array<int32_t, 4>& retraction_mm);
// pose_clearance(...) >= margin_m, decided point by point: a point whose distance to a contour's
// bounding box is at least the margin keeps it there, and the first point inside the margin ends it
// (the checks against the joint profiles of a change of cross-section, up to 30,000 points each).
bool pose_keeps(const std::vector<Eigen::Vector2f>& profile_yz_m, const envelope::EnvelopeConfig& envelope,
                const std::array<int32_t, 4>& retraction_mm, double margin_m);
Plan plan_retraction(const std::vector<Eigen::Vector2f>& profile_yz_m, const envelope::EnvelopeConfig& envelope,
                     double margin_m, int step_mm, int max_mm);
// The clearing pose that the actuators reach soonest from `from` (all move at once, at one speed: the
// least largest travel; then the least retraction). For when plan_retraction's pose, the least
// retraction, cannot be reached before the obstacle: the arm's and an antenna's travel often add up,
// and sharing it between them halves the time.
Plan quickest_retraction(const std::vector<Eigen::Vector2f>& profile_yz_m, const envelope::EnvelopeConfig& envelope,
                         double margin_m, int step_mm, int max_mm, const std::array<int32_t, 4>& from_mm);
// The largest travel of any actuator between two poses.
int32_t largest_travel_mm(const std::array<int32_t, 4>& a, const std::array<int32_t, 4>& b);
// Least signed distance of a profile to the contours over the way from one pose to another, the
// actuators moving at once at one speed (each stops at its target), sampled every step_mm of travel:
// both poses and what lies between. A contour that only the moving sweeps over a point (a wire or a
// tube between where an antenna is and where it goes) is clear at either end.
double path_clearance(const std::vector<Eigen::Vector2f>& profile_yz_m, const envelope::EnvelopeConfig& envelope,
                      const std::array<int32_t, 4>& from_mm, const std::array<int32_t, 4>& to_mm, int step_mm);
// path_clearance(...) >= margin_m, pose by pose with pose_keeps (the way check's question; from a
// fail-safe pose, a metre of travel, it had taken the full minimum over the arm's surroundings at a
// hundred poses, and the host fell further behind).
bool path_keeps(const std::vector<Eigen::Vector2f>& profile_yz_m, const envelope::EnvelopeConfig& envelope,
                const std::array<int32_t, 4>& from_mm, const std::array<int32_t, 4>& to_mm, int step_mm, double margin_m);

class Decision {
 public:
  Decision(DecisionConfig config, envelope::EnvelopeConfig envelope);
  // Sets obstacle risk levels, orders the obstacles most urgent first and returns the command for this
  // cycle. A retraction is held from now until the arm has passed the obstacle, so it is planned
  // against everything the arm will be alongside meanwhile: the other obstacles and the blockers (what
  // lies in the retraction corridors) between the arm and the obstacle, seen now or remembered from
  // when they were still in view.
  Command update(std::vector<features::Obstacle>& obstacles, const Motion& motion, int64_t time_ns,
                 const std::vector<features::Obstacle>& blockers = {});
  // Where the arm is (arm_state), for the way to the next command; until it is set, the last command.
  void set_reported_retraction_mm(const std::array<int32_t, 4>& retraction_mm) { reported_mm_ = retraction_mm; }
  size_t active_holds() const { return holds_.size(); }
  const DecisionConfig& config() const { return config_; }

 private:
  void add_hold(const HoldState& h);
  // Keeps what can no longer be seen (in the heads' blind 3 m ahead of the arm, or alongside it): the
  // profiles of obstacles and blockers until the arm has passed them.
  void remember(const std::vector<features::Obstacle>& obstacles, const std::vector<features::Obstacle>& blockers,
                const Motion& motion);
  // The remembered entries between these chainages (any overlap), ascending.
  void remembered_between(double lo_m, double hi_m, std::vector<uint32_t>& entries) const;
  // Appends the profiles remembered between these chainages, gathered (gather()).
  void append_remembered(double lo_m, double hi_m, std::vector<Eigen::Vector2f>& out) const;
  // The profiles of these remembered entries (and own, when given), one point per
  // features::kProfileCell_m square of the cross-section: of those in it, the nearest the working
  // position's contours. A change of cross-section alongside the arm is remembered from every cycle
  // that saw it, the same squares again and again: on a generated run (seed 504, a deep transition
  // over the whole arch) 200 entries and 19,000 points, and the plans against them took 230-330 ms a
  // cycle. Every remembered point stays within a square's diagonal (28 mm) of one gathered, as every
  // point of an obstacle does of its profile (features::cover_section).
  void gather(const std::vector<uint32_t>& entries, const std::vector<Eigen::Vector2f>* own, std::vector<Eigen::Vector2f>& out) const;
  // A profile point's clearance to the working position's contours (the least over them).
  double working_clearance_m(const Eigen::Vector2f& p) const;
  // One cycle's plans, by the remembered entries (indices into memory_, ascending) they were made
  // against: the profile points they cover.
  struct Planned {
    std::shared_ptr<const std::vector<Eigen::Vector2f>> joint;
    Plan plan;
    std::optional<bool> heading_clears;  // the pose the arm heads to keeps the plan's margin (asked once)
  };
  using PlanCache = std::map<std::vector<uint32_t>, Planned>;
  // plan_retraction's result for the entries of key (plus own_profile), from a plan for a subset of
  // them, when that tells it; nothing otherwise.
  std::optional<Plan> plan_for_superset(const PlanCache& plans, const std::vector<uint32_t>& key,
                                        const std::vector<Eigen::Vector2f>& own_profile, double plan_margin) const;

  struct Remembered {
    double lo_m, hi_m;                      // chainage span
    std::vector<Eigen::Vector2f> profile;   // cross-section
    std::vector<float> clearance_m;         // of each profile point: working_clearance_m
  };
  DecisionConfig config_;
  envelope::EnvelopeConfig envelope_;
  std::vector<HoldState> holds_;
  std::vector<Remembered> memory_;
  std::array<int32_t, 4> last_command_mm_{};  // where the arm is heading (the last command)
  std::optional<std::array<int32_t, 4>> reported_mm_;  // where it is
  std::map<int32_t, int8_t> track_risk_;  // last risk of each tracked obstacle, for the hysteresis
  struct Sightings {
    int cycles = 0;
    int64_t last_ns = 0;
  };
  std::map<int32_t, Sightings> sightings_;  // per track: in how many cycles it was seen
};

}  // namespace tg::decision
