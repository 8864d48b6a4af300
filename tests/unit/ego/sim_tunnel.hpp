// Simulated tunnel sequences with exact truth for the ego-motion tests and the registration
// benchmark: the foundation's TunnelWorld and SimLidar, heads on the train, CAN-like odometry with a
// scale error, and optionally lining features (catenary cantilevers, brackets) at given spacings.
#pragma once

#include <Eigen/Geometry>

#include <memory>
#include <vector>

#include "firmware/sim/sim_lidar.hpp"
#include "firmware/sim/tunnel_world.hpp"
#include "host/decision/decision.hpp"
#include "host/ego_motion/ego_motion.hpp"

namespace tg::test {

struct SimTunnelConfig {
  double speed_m_s = 10.0 / 3.6;
  double odometry_scale = 1.0;          // 1.01: the odometry reads 1 % long
  double start_chainage_m = 100.0;
  double feature_spacing_m = 0.0;       // 0: a smooth tube; else a cantilever every this many metres
  double bracket_spacing_m = 0.0;       // 0: none; else a small bracket on the arch every this many metres
  double curve_radius_m = 0.0;          // 0: straight; else curving left with this radius (>= 5000 on a high-speed line)
  double joint_spacing_m = 0.0;         // construction joints of the lining (grooves), 0: none
  double range_sigma_m = 0.02;
  double max_range_m = 60.0;
  std::vector<Eigen::Isometry3d> heads;  // vehicle_from_lidar; empty: the demo's F1 head
  std::vector<sim::Obstacle> obstacles;  // more obstacles (see bracket_on_lining)
  uint64_t seed = 7;
};

struct SimScan {
  ego::Scan scan;                              // all heads, vehicle frame, times relative to scan.time_ns
  Eigen::Isometry3d truth_world_from_vehicle;  // at scan.time_ns
  decision::Motion odometry;                   // at scan.time_ns, with the configured scale error
  int points_per_head = 0;
};

// A box standing on the arch at angle_deg about the arch centre, protruding by size.z (the scenario
// files' on_lining placement).
sim::Obstacle bracket_on_lining(int32_t id, double chainage_m, double angle_deg, const Eigen::Vector3d& size_m);

class SimTunnel {
 public:
  explicit SimTunnel(SimTunnelConfig config);
  SimScan scan(int64_t n);  // scan n ends at epoch + (n + 1) * 100 ms
  // Head h's frame n alone, as its driver delivers it (LiDAR frame), and the odometry at its end.
  lidar::LidarFrame head_frame(size_t h, int64_t n);
  decision::Motion odometry_at(int64_t t_ns) const;
  const SimTunnelConfig& config() const { return config_; }
  const sim::TunnelWorld& world() const { return *world_; }
  // Radial distance of a world point from the arch surface (metres, + inside), for wall thickness.
  double arch_residual_m(const Eigen::Vector3d& world_point) const;

 private:
  SimTunnelConfig config_;
  std::unique_ptr<sim::TunnelWorld> world_;
  sim::ConstantSpeedMotion motion_;
  std::vector<std::unique_ptr<sim::SimLidar>> lidars_;
};

// A head like the demo's F1 (deploy/config/demo/head-F1.yaml): 4.5 m up, tilted 20 deg up at the vault
// (the demo's own is tilted 17 deg since 2026-12-17; the ego-motion tests and figures keep this one).
Eigen::Isometry3d demo_head_f1();
Eigen::Isometry3d demo_head_f2();

}  // namespace tg::test
