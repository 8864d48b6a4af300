// The arm's envelope swept along the predicted path: the track through the vehicle origin, tangent to
// the vehicle x axis, of constant curvature (a straight line when the curvature is 0), for either
// direction of travel. A dense-map point is expressed in track coordinates of that path (s along it,
// y to its left, z up), which puts it in the cross-section plane the arm will have when it gets
// there; its signed distance to the actuator contours in that plane is its clearance.
//
// Two poses of the same contours are kept: the working position (retraction 0), from which the
// avoidance is computed (absolute, idempotent), and the arm's reported pose (what it clears now).
// The inflated envelope is the plain one grown by the margin (Minkowski sum with a disc): its signed
// distance is exactly the plain one minus the margin, so it is never built as a polygon. Pure.
#pragma once

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "host/densify/dense_window.hpp"
#include "host/envelope/arm_envelope.hpp"

namespace tg::envelope {

// Track coordinates (s, y, z) of a vehicle-frame point on a path of constant curvature through the
// vehicle origin, tangent to +x (curvature > 0 bends towards +y). Exact (the arc, not a parabola).
Eigen::Vector3d track_from_vehicle(const Eigen::Vector3d& p_m, double curvature_per_m);
Eigen::Vector3d vehicle_from_track(const Eigen::Vector3d& t_m, double curvature_per_m);

// Why this reported arm state cannot be used (an actuator beyond its range), or nothing.
std::optional<std::string> retraction_problem(const std::array<int32_t, 4>& retraction_mm, size_t actuators,
                                              int32_t max_retraction_mm);

struct PathPrediction {
  int direction = 1;             // +1 end A leads (ahead = +x), -1 end B leads, 0 standstill: both
  double curvature_per_m = 0.0;  // of the track here, 1/radius, > 0 curving left towards +x
};

// A dense-map point in the watched zone: ahead of a leading face, near the working-position envelope.
struct ZonePoint {
  uint32_t index;           // into the dense map
  int8_t direction;         // +1: ahead of end A, -1: ahead of end B
  int8_t actuator;          // nearest actuator at the working position (arm_state index)
  uint8_t frame_slot;       // dense map frame (0 = newest)
  float s_m;                // along the path from the vehicle origin, signed (track coordinates)
  float ahead_m;            // along the path from the leading face
  float y_m, z_m;           // cross-section position on the path
  float clearance_m;        // signed distance to the plain envelope at the working position (< 0 inside)
  float clearance_now_m;    // the same at the arm's reported pose
};

struct SweepCounters {
  int64_t points = 0;       // dense-map points looked at
  int64_t non_finite = 0;   // NaN / inf coordinates: the map cannot be trusted
  int64_t ahead = 0;        // within the zone ahead of a leading face
  int64_t watched = 0;      // of those, within watch distance of the envelope
};

class SweptEnvelope {
 public:
  explicit SweptEnvelope(EnvelopeConfig config);
  // Poses the "now" contours at the arm's reported retraction (checked by retraction_problem first).
  void set_reported_retraction_mm(const std::array<int32_t, 4>& retraction_mm);
  // Every dense-map point within watch_m of the working-position envelope (plain contour) inside the
  // zone ahead, appended to out in dense-map order.
  SweepCounters sweep(std::span<const densify::DensePoint> map, const PathPrediction& path, double watch_m,
                      std::vector<ZonePoint>& out) const;

  // One point (vehicle frame): the same computation as sweep, for tests and features.
  struct PointClearance {
    double s_m, y_m, z_m;
    double clearance_m;      // working position, plain
    double clearance_now_m;  // reported pose, plain
    int actuator;
  };
  PointClearance classify(const Eigen::Vector3d& p_m, double curvature_per_m) const;

  double margin_m() const { return config_.margin_m; }
  const EnvelopeConfig& config() const { return config_; }
  const ArmEnvelope& working() const { return working_; }
  const ArmEnvelope& reported() const { return reported_; }
  // Centroid (y, z) of each actuator's working contour.
  const std::vector<Eigen::Vector2d>& centroids() const { return centroids_; }

 private:
  EnvelopeConfig config_;
  ArmEnvelope working_;   // retraction 0
  ArmEnvelope reported_;  // at the reported retraction
  Eigen::Vector2d lo_, hi_;  // bounding box (y, z) of the working contours
  std::vector<Eigen::Vector2d> centroids_;
};

}  // namespace tg::envelope
