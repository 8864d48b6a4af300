// A simulated Livox-Horizon-like LiDAR: casts its scan pattern into the tunnel world from a head
// mounted on the moving train and returns frames as a real driver would (points in the LiDAR frame,
// per-point time offsets, the train's motion during the frame included).
//
// What makes it a sensor and not a ray tracer (and what makes 5 mm objects hard):
//  - the beam is not a line: its footprint (divergence 0.03 x 0.28 deg, 5 mm x 49 mm at 10 m) is
//    sampled wherever an obstacle is near, and everything inside it returns light. Surfaces closer
//    in range than the pulse can separate blend into one return at their energy-weighted mean range
//    (a "mixed pixel" between a thin object and the lining behind it); the others are separate
//    returns, of which the first (or the strongest) is reported. A thin object that fills a tenth of
//    the footprint moves the point a tenth of the way towards itself;
//  - returns weaker than a 10 % reflectivity target at maximum range are lost; range noise grows as
//    the return weakens (2 cm at 20 m on a bright target); the true beam leaves at a slightly
//    different angle than the one reported (angular noise); a few returns come from nowhere (false
//    alarms); nothing nearer than the blind zone.
// Deterministic: frame n depends only on (world, config, mount, motion, n).
#pragma once

#include <Eigen/Geometry>

#include <cstdint>
#include <memory>

#include "firmware/lidar/lidar_frame.hpp"
#include "firmware/sim/motion.hpp"
#include "firmware/sim/scan_pattern.hpp"
#include "firmware/sim/tunnel_world.hpp"

namespace tg::config {
class Node;
}

namespace tg::sim {

enum class ReturnMode : uint8_t { kFirst, kStrongest, kDual };

struct SimLidarConfig {
  double points_per_s = 240'000;          // Livox Horizon, single return
  double frame_rate_hz = 10;
  double fov_horizontal_deg = 81.7;
  double fov_vertical_deg = 25.1;
  double range_sigma_m = 0.02;            // 1 sigma on an 80 % target at 20 m (Horizon: 2 cm)
  double angular_sigma_deg = 0.025;       // 1 sigma, true vs reported beam direction (Horizon: < 0.05 deg)
  double divergence_horizontal_deg = 0.03;  // full beam width, Horizon
  double divergence_vertical_deg = 0.28;
  double min_range_m = 0.5;               // blind zone
  double max_range_m = 90;                // a 10 % reflectivity target is still seen here (Horizon: 90 m)
  double return_separation_m = 0.5;       // surfaces nearer each other in range than this blend into one return
  ReturnMode return_mode = ReturnMode::kFirst;
  double false_alarm_ratio = 1e-4;        // share of returns from nowhere (Livox: 0.01 %)
  uint64_t seed = 1;
};

// Reads the optional "sim" settings of a LiDAR (keys as the fields above, angles in degrees), starting
// from the defaults; finishes the node.
SimLidarConfig parse_sim_lidar_config(config::Node& node);

class SimLidar {
 public:
  // The world must outlive the LiDAR.
  SimLidar(const TunnelWorld& world, const SimLidarConfig& config, const Eigen::Isometry3d& vehicle_from_lidar,
           const ConstantSpeedMotion& motion);
  // Frame number n of this LiDAR: starts at motion.epoch_ns + n / frame_rate (simulated time).
  lidar::LidarFrame frame(int64_t n);
  int64_t frame_start_ns(int64_t n) const;
  const SimLidarConfig& config() const { return config_; }

  struct Counters {
    int64_t beams = 0;             // beams fired
    int64_t footprint_sampled = 0; // beams near an obstacle, whose footprint was sampled
    int64_t mixed = 0;             // returns blended from more than one surface
    int64_t lost = 0;              // beams without a return (too weak, too far, blind zone)
  };
  const Counters& counters() const { return counters_; }

 private:
  const TunnelWorld& world_;
  SimLidarConfig config_;
  Eigen::Isometry3d vehicle_from_lidar_;
  ConstantSpeedMotion motion_;
  ScanPattern pattern_;
  std::shared_ptr<const WorldRegion> region_;
  std::vector<Beam> beams_;
  Counters counters_;
};

// Exact pose of the vehicle in the map frame L(0) (alignment.hpp) at simulated time t: ground truth
// for ego-motion, on straight and curved alignments alike.
Eigen::Isometry3d map_from_vehicle(const TunnelWorld& world, const ConstantSpeedMotion& motion, int64_t t_ns);

}  // namespace tg::sim
