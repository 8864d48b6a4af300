// The arm decision: from the obstacles of a cycle, the retraction of each actuator that restores
// clearance plus the safety margin, held until the arm has passed the obstacle (track-fixed, by
// chainage), so that the arm does not chatter; and the risk level of each obstacle and overall.
// Stateful, but time and motion are inputs: replaying the same inputs gives the same commands.
#pragma once

#include <array>
#include <cstdint>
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
};

DecisionConfig parse_decision_config(config::Node& node);

struct Motion {
  bool valid = false;
  double chainage_m = 0;    // of the vehicle origin at the cycle time
  double speed_m_s = 0;
  int direction = 0;        // +1 end A leads, -1 end B leads, 0 standstill
};

struct Command {
  std::array<int32_t, 4> retraction_mm{};
  int8_t risk_level = 0;
  int urgent = -1;          // 0 when the first obstacle (most urgent first) set the command, -1 none
  std::string reason;
};

class Decision {
 public:
  Decision(DecisionConfig config, envelope::EnvelopeConfig envelope);
  // Sets obstacle risk levels, orders the obstacles most urgent first and returns the command for this
  // cycle. Retractions are absolute (from the working position), computed from each obstacle's
  // clearance to the envelope at the working position, so they do not depend on where the arm
  // happens to be while it moves.
  Command update(std::vector<features::Obstacle>& obstacles, const Motion& motion, int64_t time_ns);
  size_t active_holds() const { return holds_.size(); }

 private:
  struct Hold {
    int actuator;
    int32_t target_mm;
    double release_chainage_m;  // the arm has passed the obstacle once its trailing face is beyond this
    int direction;
    int64_t not_before_ns;
  };
  void add_hold(const Hold& h);

  DecisionConfig config_;
  envelope::EnvelopeConfig envelope_;
  std::vector<Hold> holds_;
};

}  // namespace tg::decision
