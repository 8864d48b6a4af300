// The arm's envelope: one 2-D contour per actuator (arm body, antennas) in the vehicle y-z plane,
// posed by the reported retraction of each actuator, swept along the track over the zone ahead. The
// arm actuator carries every antenna with it. Pure.
#pragma once

#include <Eigen/Core>

#include <array>
#include <string>
#include <vector>

#include "host/envelope/contour.hpp"

namespace tg::config {
class Node;
}

namespace tg::envelope {

struct ActuatorShape {
  std::string name;
  Polygon contour_m;                   // at the working position (retraction 0)
  Eigen::Vector2d retract_direction;   // unit (y, z): how the contour moves per metre of retraction
};

// A contour that is watched for obstacles but does not move: the lining between two antennas is part
// of the detection width (the reference system's 5 m for 3 GPRs) though no antenna runs there.
struct MonitorShape {
  std::string name;
  Polygon contour_m;
};

struct EnvelopeConfig {
  std::vector<ActuatorShape> actuators;  // index = arm_state actuator index; 0 is the arm
  std::vector<MonitorShape> monitor;     // watched only (obstacles there are reported, never acted on)
  double margin_m = 0.03;                // safety inflation of every contour
  double monitor_band_m = 0.15;          // beyond the plain contour: points nearer than this are watched
  double zone_near_m = 3.0;              // zone ahead of the arm's leading face that is checked
  double zone_far_m = 20.0;
  double arm_front_x_m = 0.75;           // vehicle x of the arm's face towards end A
  double arm_rear_x_m = -0.75;           // ... towards end B
  // How far the actuators can retract (set from decision.max_retraction_mm, not a key of its own): the
  // corridor each contour sweeps over that travel is watched for what would block the retraction.
  double corridor_travel_m = 0.0;
};

EnvelopeConfig parse_envelope_config(config::Node& node);

struct Clearance {
  double plain_m;      // signed distance to the nearest actuator's plain contour
  int actuator;        // that actuator's index
};

class ArmEnvelope {
 public:
  explicit ArmEnvelope(EnvelopeConfig config);
  // Poses the contours for the actuators' current retraction (mm, arm_state convention).
  void set_retraction_mm(const std::array<int32_t, 4>& retraction_mm);
  // Signed clearance of a cross-section point (vehicle y, z).
  Clearance clearance(const Eigen::Vector2d& yz_m) const;
  // Along-track distance ahead of the leading face for a vehicle x; direction +1 end A leads, -1 end B.
  double distance_ahead_m(double x_m, int direction) const;
  const EnvelopeConfig& config() const { return config_; }
  // The contours as posed now, one per actuator.
  const std::vector<Polygon>& posed() const { return posed_; }

 private:
  EnvelopeConfig config_;
  std::vector<Polygon> posed_;
  std::vector<Box> boxes_;  // bounding box of each posed contour
};

}  // namespace tg::envelope
