// The one list of LCM channel names. Every publisher and subscriber takes its channel from here;
// proto/README.md documents them for lcm-spy users.
#pragma once

#include <string>
#include <string_view>

namespace tg::channel {

// Per head: <KIND>_<HEAD>, head ids such as "F1" (end A) or "R1" (end B).
inline std::string lidar(std::string_view head_id) { return "TG_LIDAR_" + std::string(head_id); }
inline std::string camera(std::string_view head_id) { return "TG_CAMERA_" + std::string(head_id); }
inline std::string device(std::string_view head_id) { return "TG_DEVICE_" + std::string(head_id); }
// tg::arm_state as the arm controller reports it on the vehicle CAN bus, read by the head with the
// CAN connection (TG_ARM_STATE is tg-host's, from Modbus).
inline std::string arm_can(std::string_view head_id) { return "TG_ARM_CAN_" + std::string(head_id); }
// Heartbeat of a process: TG_HEARTBEAT_HOST, TG_HEARTBEAT_HEAD_F1, TG_HEARTBEAT_SUPERVISOR ...
inline std::string heartbeat(std::string_view process, std::string_view instance = {}) {
  std::string name = "TG_HEARTBEAT_" + std::string(process);
  if (!instance.empty()) name += "_" + std::string(instance);
  return name;
}

inline constexpr std::string_view kLidarPattern = "TG_LIDAR_.*";  // every head's LiDAR, for one subscription
inline constexpr std::string_view kCameraPattern = "TG_CAMERA_.*";
inline constexpr std::string_view kHeartbeatPattern = "TG_HEARTBEAT_.*";
inline constexpr std::string_view kDevicePattern = "TG_DEVICE_.*";

inline constexpr std::string_view kOdometry = "TG_ODOM";        // tg::odometry from the CAN head
inline constexpr std::string_view kArmState = "TG_ARM_STATE";   // tg::arm_state, republished by tg-host
inline constexpr std::string_view kObstacles = "TG_OBSTACLES";  // tg::obstacle_list from tg-host
inline constexpr std::string_view kRisk = "TG_RISK";            // tg::risk_decision from tg-host
inline constexpr std::string_view kSimTruth = "TG_SIM_TRUTH";  // tg::sim_truth from tg-sim-truth (simulation only)
inline constexpr std::string_view kEgoMotion = "TG_EGO_MOTION"; // tg::ego_motion from tg-host, per cycle

}  // namespace tg::channel
