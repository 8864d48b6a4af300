// Configuration sections of the real drivers (lidar.ouster, lidar.livox, lidar.pcap, camera.*,
// odometry.socketcan/candump, ptp), validated at start like every other key (common/config.hpp).
// Paths are relative to the configuration file.
#pragma once

#include <Eigen/Geometry>

#include <cstdint>
#include <string>

#include "firmware/camera/aravis_source.hpp"
#include "firmware/camera/camera_chunker.hpp"
#include "firmware/camera/v4l2_source.hpp"
#include "firmware/sim/sim_camera.hpp"
#include "firmware/can/can_bus.hpp"
#include "firmware/time/ptp_monitor.hpp"

namespace tg::config {
class Node;
}

namespace tg::head {

struct OusterDriverConfig {
  std::string metadata;                 // sensor metadata JSON
  std::string bind_address = "0.0.0.0";
  int udp_port = 0;                     // 0: the metadata's udp_port_lidar
  int receive_buffer_bytes = 8 << 20;
  std::string clock = "auto";           // auto (from the metadata's timestamp_mode), ptp, free
  int silence_ms = 300;                 // release a frame in progress after this long without packets
};

struct PcapDriverConfig {
  std::string file;
  std::string decoder = "ouster";       // ouster, livox
  std::string metadata;                 // ouster: metadata JSON
  int udp_port = 0;                     // 0: the decoder's default
  std::string pace = "recorded";        // recorded, fast
  double speed = 1.0;
  std::string timestamps = "recorded";  // recorded (capture times), now (replay as if live)
  std::string at_end = "idle";          // idle, loop, exit
  std::string clock = "auto";
};

struct LivoxDriverConfig {
  std::string broadcast_code;           // "" connects the first device that broadcasts
  std::string device_ip;                // "" waits for the device's broadcast
  std::string host_ip = "127.0.0.1";    // where the device sends its data
  std::string bind_address = "0.0.0.0";
  int broadcast_port = 55000, device_command_port = 65000;
  int command_port = 56000, data_port = 56001, imu_port = 56002;
  std::string return_mode = "first";    // first, strongest, dual
  int imu_rate_hz = 200;                // 0 or 200
  std::string timestamp = "auto";       // auto, none, ptp, pps_gps, pps: the sync the device must report
  std::string drop_noise = "high";      // high, moderate, none: noise tags at or above this confidence are dropped
  int frame_period_ms = 100;
  double firing_rate_hz = 240'000;
  int heartbeat_ms = 1000;
  int lost_after_ms = 2000;
  int receive_buffer_bytes = 8 << 20;
  bool check_extrinsic = false;         // compare the device's extrinsic with extrinsic_rpy_deg / extrinsic_xyz_mm
  double extrinsic_rpy_deg[3] = {0, 0, 0};
  double extrinsic_xyz_mm[3] = {0, 0, 0};
};

struct LidarDriverConfigs {
  OusterDriverConfig ouster;
  PcapDriverConfig pcap;
  LivoxDriverConfig livox;
};

struct CameraConfig {
  std::string driver = "none";          // none, sim, aravis, v4l2
  double rate_hz = 10;                  // JPEG frames published per second (frames in between are skipped)
  Eigen::Isometry3d vehicle_from_camera = Eigen::Isometry3d::Identity();  // camera frame: x right, y down, z forward
  camera::Intrinsics intrinsics;        // at the native resolution (sim: from the sim section)
  camera::EncoderConfig jpeg;
  sim::SimCameraConfig sim;
  camera::AravisConfig aravis;
  camera::V4l2Config v4l2;
};

// camera: {driver, rate_hz, mount: {xyz_m, rpy_deg}, intrinsics: {fx_px, fy_px, cx_px, cy_px, distortion},
//          jpeg: {quality, max_width_px}, sim|aravis|v4l2: {...}}; finishes the node.
void parse_camera(config::Node& camera, CameraConfig& out);

struct CanOdometryConfig {
  can::SocketCanConfig socketcan;
  can::CandumpConfig candump;
  can::OdometryLayout layout;
  can::ArmLayout arm;             // odometry.arm: arm state on the same bus (optional)
};

// odometry.<driver> (socketcan: {interface, reopen_ms}; candump: {file, pace, timestamps, loop}) and
// odometry.layout (firmware/can/README.md); does not finish the odometry node.
void parse_can_odometry(config::Node& odometry, const std::string& driver, CanOdometryConfig& out);
void resolve_can_paths(CanOdometryConfig& c, const std::string& config_dir);

// ptp: {uds_address, domain, clock_step_threshold_ms, offset_warn_us}; finishes the node.
void parse_ptp(config::Node& ptp, timing::PtpMonitorConfig& out);

// Reads the section of the chosen driver (lidar.<driver>); other drivers' sections are rejected as
// unknown keys, so a config cannot carry settings that silently do nothing.
void parse_lidar_driver(config::Node& lidar, const std::string& driver, LidarDriverConfigs& out);
void resolve_lidar_paths(LidarDriverConfigs& c, const std::string& config_dir);

}  // namespace tg::head
