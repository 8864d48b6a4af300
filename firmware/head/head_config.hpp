// tg-head's configuration, validated at start (see deploy/config/*/head-*.yaml and firmware/README.md).
#pragma once

#include <Eigen/Geometry>

#include <optional>
#include <string>

#include "firmware/head/driver_config.hpp"
#include "firmware/sim/sim_lidar.hpp"

namespace tg::config {
class Node;
}

namespace tg::head {

struct HeadConfig {
  std::string head_id;        // "F1".."F4" (end A), "R1".."R4" (end B)
  std::string lcm_url;
  std::string log_level;
  std::string scenario_path;  // simulated world, needed when any driver is "sim"

  struct Lidar {
    std::string driver;       // "sim", "ouster", "livox", "pcap"
    Eigen::Isometry3d vehicle_from_lidar = Eigen::Isometry3d::Identity();
    sim::SimLidarConfig sim;
    LidarDriverConfigs drivers;  // the section of the chosen real driver
  } lidar;

  struct Odometry {
    std::string driver;       // "none", "sim", "socketcan", "candump"
    double rate_hz = 50;
    CanOdometryConfig can;    // socketcan / candump
  } odometry;

  CameraConfig camera;        // driver "none" when the head has no camera
  std::optional<timing::PtpMonitorConfig> ptp;  // ptp4l to watch; absent: PTP state unknown

  double heartbeat_hz = 10;
};

HeadConfig parse_head_config(config::Node& root);
HeadConfig load_head_config(const std::string& path);

}  // namespace tg::head
