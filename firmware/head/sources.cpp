#include "firmware/head/sources.hpp"

#include <stdexcept>

#include "firmware/can/sim_odometry.hpp"
#include "firmware/lidar/sim_source.hpp"

namespace tg::head {

std::unique_ptr<lidar::LidarSource> make_lidar_source(const HeadConfig& c, const SimContext& sim) {
  if (c.lidar.driver == "sim") {
    if (sim.world == nullptr) throw std::logic_error("sim LiDAR without a scenario");
    return std::make_unique<lidar::SimSource>(*sim.world, c.lidar.sim, c.lidar.vehicle_from_lidar, sim.motion);
  }
  throw std::logic_error("unknown LiDAR driver '" + c.lidar.driver + "' passed validation");
}

std::unique_ptr<can::OdometrySource> make_odometry_source(const HeadConfig& c, const SimContext& sim) {
  if (c.odometry.driver == "none") return nullptr;
  if (c.odometry.driver == "sim") return std::make_unique<can::SimOdometry>(sim.motion);
  throw std::logic_error("unknown odometry driver '" + c.odometry.driver + "' passed validation");
}

}  // namespace tg::head
