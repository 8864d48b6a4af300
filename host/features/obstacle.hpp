// An obstacle as the host pipeline sees it, in the vehicle frame of the cycle it was found in.
#pragma once

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <vector>

#include "host/features/obb.hpp"

namespace tg::features {

// The side of the cross-section's squares a profile keeps one point of (features::cover_section; the
// decision's remembered profiles, gathered for a plan).
inline constexpr double kProfileCell_m = 0.02;
// The square a cross-section point (track y, z) lies in, as one key.
inline int64_t profile_cell(const Eigen::Vector2f& yz_m) {
  const auto iy = static_cast<int64_t>(std::floor(yz_m.x() / kProfileCell_m));
  const auto iz = static_cast<int64_t>(std::floor(yz_m.y() / kProfileCell_m));
  return iy * 1'000'003 + iz;
}

struct Obstacle {
  int32_t track_id = 0;                // stable id across cycles (tracking), >= 1 once tracked
  int8_t obstacle_class = 0;           // tg::obstacle::CLASS_*
  int8_t direction = 1;                // +1 ahead of end A, -1 ahead of end B
  int actuator = -1;                   // nearest actuator (arm_state index)
  int points = 0;
  bool noise_only = false;             // every seed only the lining's noise inside the margin: a lining patch by that alone (classify_chains)
  Eigen::Vector3d centroid_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d min_m = Eigen::Vector3d::Zero();   // axis-aligned bounds in the vehicle frame
  Eigen::Vector3d max_m = Eigen::Vector3d::Zero();
  OrientedBox box;                     // oriented bounding box (fit_box; a lining patch: pca_box), vehicle frame
  double volume_m3 = 0;                // shape-aware estimate (features/obb.hpp); a lining patch (cross-section change): its PCA box's
  double height_m = 0;                 // how far it stands out of the lining (0 when it is the lining)
  double clearance_m = 0;              // signed, to the plain envelope at the working position (negative = intrusion); tracked: the least of its track over tracking.clearance_hold_s
  double clearance_now_m = 0;          // signed, to the plain envelope at the arm's current pose; with what lies in the retraction corridors at its chainage (include_corridor_parts)
  double clearance_mean_m = 0;         // each cycle's own clearance_m (before the hold) over the last 3 s of its track
  double clearance_std_m = 0;          // its standard deviation over the same time
  double distance_ahead_m = 0;         // from the arm's leading face to the nearest point, along the path
  double lateral_m = 0;                // centroid in the cross-section where the arm will meet it (track y)
  double vertical_m = 0;               // ... (track z, above rail top)
  double chainage_near_m = 0;          // track span of the obstacle
  double chainage_far_m = 0;
  double chainage_m = 0;               // of its centroid (track-fixed, as lateral_m and vertical_m)
  // A thin object's clearance at its top as its sampling puts it (describe.cpp, sampled_tip), where in
  // the cross-section, and the lining's normal there (unit, out of the lining, track y z): taken by
  // extend_thin_tops once its class is final. NaN: not estimated.
  double tip_clearance_m = NAN;
  Eigen::Vector2f tip_yz_m = Eigen::Vector2f::Zero();
  Eigen::Vector2f tip_normal_yz = Eigen::Vector2f::Zero();
  int8_t risk_level = 0;               // tg::obstacle::RISK_*, set by the decision
  // Its cross-section (track y, z) where the arm will meet it: the points nearest the envelope and a
  // spread of the others (at most a few dozen). The decision poses the contours against it to find a
  // retraction that clears it; empty: only the clearance is known.
  std::vector<Eigen::Vector2f> profile_yz_m;
};

}  // namespace tg::features
