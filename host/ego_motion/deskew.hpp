// Motion compensation within a scan: a point measured dt before the scan's reference time is moved
// to where it is seen from the vehicle at that time, under a constant velocity (KISS-ICP's deskew).
// At 5 km/h a 100 ms frame spans 14 cm: without this the dense map would be smeared by as much.
#pragma once

#include <Eigen/Geometry>

#include <cstdint>
#include <vector>

#include "host/ego_motion/degeneracy.hpp"

namespace tg::ego {

// velocity: [rad/s; m/s] on the vehicle axes. dt_ns: point time minus reference time.
// Non-finite points are left as they are.
void deskew(std::vector<Eigen::Vector3d>& points_m, const std::vector<int32_t>& dt_ns, const Vector6d& velocity);

}  // namespace tg::ego
