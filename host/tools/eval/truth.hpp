// Ground truth of a simulated run, computed from the world itself: for every obstacle its exact
// geometry, the part of it inside the tunnel (centroid, extent, volume), how far it stands out of
// the lining, whether it lies within the antennas' detection width, and its clearance to the arm +
// antenna envelope at the working position (host/envelope, the host's own configuration); and at
// any instant, with the arm posed as it really was, where each obstacle is relative to the arm and
// its clearance in the zone ahead and alongside the arm. Pure: time and arm pose are inputs.
#pragma once

#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "firmware/sim/motion.hpp"
#include "firmware/sim/tunnel_world.hpp"
#include "host/envelope/arm_envelope.hpp"

namespace tg::eval {

struct TruthObstacle {
  int32_t id = 0;
  std::string kind;
  int8_t obstacle_class = 0;            // tg::obstacle::CLASS_*
  double s_min_m = 0, s_max_m = 0;      // chainage span
  std::vector<sim::Primitive> parts;    // exact geometry, track frame
  Eigen::Vector3d centroid_m = Eigen::Vector3d::Zero();  // of the part inside the tunnel, track frame
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();      // its extent along its own axes, largest first
  double volume_m3 = 0;                 // inside the tunnel (a recess: the space it opens behind the lining)
  double protrusion_m = 0;              // how far it stands out of the lining, at most
  double width_m = 0;                   // its smallest extent (what the 5 mm requirement is about)
  double clearance_working_m = 0;       // to the plain envelope at the working position (arm alongside it)
  int actuator_working = -1;
  double angle_min_deg = 0, angle_max_deg = 0;  // its angular span about the arch centre
  bool in_detection_width = false;      // within the angular span of the antennas
  bool compact = false;                 // no extent above 1 m: position, size and volume are scored
  bool recess = false;                  // a niche: the lining steps away, nothing can intrude
  // Its surface as the envelope sees it: the envelope is swept along the track, so a clearance depends
  // only on the cross-section position; each distinct (y, z) (2 mm apart) is kept once with the span of
  // chainage it occupies and its clearance at the working position.
  struct ProfilePoint {
    Eigen::Vector2d yz_m;
    double s_min_m, s_max_m;
    double clearance_working_m;
    int actuator_working;
  };
  std::vector<ProfilePoint> profile;
};

// The instant-by-instant truth of one obstacle (see proto/sim_truth_obstacle.lcm).
struct ObstacleState {
  int32_t id = 0;
  double distance_ahead_m = 0;
  double threat_ahead_m = INFINITY;  // to its nearest point intruding into the inflated envelope (working position)
  bool in_zone = false;
  double clearance_zone_m = 0;      // its part in the zone, arm at the working position
  double clearance_zone_now_m = 0;  // ... with the arm as it is
  bool at_arm = false;
  double clearance_arm_m = 0;
  int actuator = -1;
  Eigen::Vector3d centroid_vehicle_m = Eigen::Vector3d::Zero();
};

struct TruthSample {
  int64_t t_ns = 0;
  double chainage_m = 0;
  double velocity_m_s = 0;
  int direction = 1;
  std::array<int32_t, 4> retraction_mm{};
  bool arm_known = false;
  std::vector<ObstacleState> obstacles;
};

class TruthModel {
 public:
  // The world must outlive the model.
  TruthModel(const sim::TunnelWorld& world, const sim::ConstantSpeedMotion& motion, envelope::EnvelopeConfig envelope);

  // Static truth of the obstacles whose span meets [s_lo, s_hi], made on first use; the ones made
  // by this call are appended to fresh (so that a writer records each obstacle once).
  std::vector<const TruthObstacle*> obstacles_near(double s_lo, double s_hi, std::vector<const TruthObstacle*>* fresh = nullptr);
  // Forgets static truth of obstacles behind s (bounded memory on long runs).
  void forget_before(double s);

  // The truth at simulated time t with the arm posed at retraction; direction: the leading end.
  TruthSample sample(int64_t t_ns, const std::array<int32_t, 4>& retraction_mm, bool arm_known, int direction);

  const envelope::EnvelopeConfig& envelope() const { return envelope_config_; }
  const sim::ConstantSpeedMotion& motion() const { return motion_; }
  const sim::TunnelWorld& world() const { return world_; }
  // Angular span of the antennas (actuators 1..) about the arch centre, degrees, and the arc length it covers.
  double width_min_deg() const { return width_min_deg_; }
  double width_max_deg() const { return width_max_deg_; }
  double width_arc_m() const;

 private:
  TruthObstacle describe(const sim::Obstacle& o) const;

  const sim::TunnelWorld& world_;
  sim::ConstantSpeedMotion motion_;
  envelope::EnvelopeConfig envelope_config_;
  envelope::ArmEnvelope working_;   // retraction 0
  envelope::ArmEnvelope posed_;     // as the arm is
  double width_min_deg_ = 0, width_max_deg_ = 0;
  struct Known {
    std::unique_ptr<TruthObstacle> truth;
    std::array<int32_t, 4> posed_for{};   // the retraction posed_clearance was computed for
    bool posed_valid = false;
    std::vector<double> posed_clearance;  // per profile point, at that retraction
  };
  std::map<int32_t, Known> known_;
};

}  // namespace tg::eval
