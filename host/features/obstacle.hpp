// An obstacle as the host pipeline sees it, in the vehicle frame of the cycle it was found in.
#pragma once

#include <Eigen/Core>

#include <cstdint>

namespace tg::features {

struct Obstacle {
  int32_t track_id = 0;
  int8_t obstacle_class = 0;           // tg::obstacle::CLASS_*
  int actuator = -1;                   // nearest actuator (arm_state index)
  int points = 0;
  Eigen::Vector3d centroid_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d min_m = Eigen::Vector3d::Zero();   // axis-aligned bounds in the vehicle frame
  Eigen::Vector3d max_m = Eigen::Vector3d::Zero();
  double clearance_m = 0;              // signed, to the plain envelope at the working position (negative = intrusion)
  double clearance_now_m = 0;          // signed, to the plain envelope at the arm's current pose
  double distance_ahead_m = 0;         // from the arm's leading face to the nearest point
  double chainage_near_m = 0;          // track span of the obstacle
  double chainage_far_m = 0;
  int8_t risk_level = 0;               // tg::obstacle::RISK_*, set by the decision
};

}  // namespace tg::features
