// Builds the drivers a head's configuration names. The one place where a driver name becomes code.
#pragma once

#include <memory>

#include "firmware/camera/camera_source.hpp"
#include "firmware/can/odometry_source.hpp"
#include "firmware/head/head_config.hpp"
#include "firmware/lidar/lidar_source.hpp"
#include "firmware/sim/motion.hpp"
#include "firmware/sim/odometry_model.hpp"
#include "firmware/sim/tunnel_world.hpp"

namespace tg::head {

// What simulated drivers share within one head process.
struct SimContext {
  const sim::TunnelWorld* world = nullptr;  // null when no driver is "sim"
  sim::ConstantSpeedMotion motion;
  sim::OdometryErrors odometry_errors;      // how the simulated wheel tachometer errs
};

std::unique_ptr<lidar::LidarSource> make_lidar_source(const HeadConfig& config, const SimContext& sim);
// Null when the head has no camera (driver "none").
std::unique_ptr<camera::CameraSource> make_camera_source(const HeadConfig& config, const SimContext& sim);
// Null when the head carries no odometry (driver "none").
std::unique_ptr<can::OdometrySource> make_odometry_source(const HeadConfig& config, const SimContext& sim);

}  // namespace tg::head
