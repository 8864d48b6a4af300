// The arm's envelope swept along the predicted path: the track through the vehicle origin, tangent to
// the vehicle x axis, of constant curvature (a straight line when the curvature is 0), for either
// direction of travel. A dense-map point is expressed in track coordinates of that path (s along it,
// y to its left, z up), which puts it in the cross-section plane the arm will have when it gets
// there; its signed distance to the actuator contours in that plane is its clearance.
//
// Two poses of the same contours are kept: the working position (retraction 0), from which the
// avoidance is computed (absolute, idempotent), and the arm's reported pose (what it clears now).
// Speed: a dense map has 240,000 points and tens of thousands lie near the envelope (the lining the
// antennas run along). A grid of the working envelope's signed distance and contour coordinate (1 cm
// nodes, built once) rejects and places them in a few nanoseconds each; only points that may be
// candidates (nearer than the band) get the exact distance.
// The inflated envelope is the plain one grown by the margin (Minkowski sum with a disc): its signed
// distance is exactly the plain one minus the margin, so it is never built as a polygon. Pure.
#pragma once

#include <Eigen/Core>

#include <array>
#include <memory>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "host/densify/dense_window.hpp"
#include "host/envelope/arm_envelope.hpp"
#include "host/envelope/contour.hpp"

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
  int8_t contour;           // nearest watched contour at the working position: an actuator (arm_state
                            // index), or actuators + k for monitor contour k
  uint8_t frame_slot;       // dense map frame (0 = newest)
  bool exact;               // clearance_m computed exactly (every point nearer than exact_below_m is)
  float s_m;                // along the path from the vehicle origin, signed (track coordinates)
  float ahead_m;            // along the path from the leading face
  float y_m, z_m;           // cross-section position on the path
  float clearance_m;        // signed distance to that contour (plain, working position; < 0 inside);
                            // farther than exact_below_m: interpolated from the distance grid (< 1 mm off)
  float u_m;                // along the nearest contour's offset curve (ContourFrame), for the lining cells
};

struct SweepCounters {
  int64_t points = 0;       // dense-map points looked at
  int64_t non_finite = 0;   // NaN / inf coordinates: the map cannot be trusted
  int64_t ahead = 0;        // within the zone ahead of a leading face
  int64_t watched = 0;      // of those, within watch distance of the envelope
  int64_t exact = 0;        // of those, with exact clearance
  int64_t corridor = 0;     // points in the actuators' retraction corridors (not watched otherwise)
};

class SweptEnvelope {
 public:
  explicit SweptEnvelope(EnvelopeConfig config);
  ~SweptEnvelope();
  SweptEnvelope(const SweptEnvelope&) = delete;
  SweptEnvelope& operator=(const SweptEnvelope&) = delete;
  SweptEnvelope(SweptEnvelope&&) noexcept;

  // Poses the "now" contours at the arm's reported retraction (checked by retraction_problem first).
  void set_reported_retraction_mm(const std::array<int32_t, 4>& retraction_mm);
  // Whether any actuator is reported away from the working position (the "now" contours differ).
  bool reported_retracted() const { return reported_retracted_; }
  // Every dense-map point within watch_m of the working-position envelope (plain contour) inside the
  // zone ahead, appended to out in dense-map order. Points nearer than exact_below_m get the exact
  // signed distance; the others (which only feed the lining model) the grid's.
  // corridor_out (optional): the other points of the zone ahead that lie in an actuator's retraction
  // corridor (within the margin): what a retraction must not run into (clearance_m: grid distance to
  // the nearest corridor, contour -1, u 0). threads: the map is swept in that many parts at once
  // (common/parallel.hpp), with the same result.
  SweepCounters sweep(std::span<const densify::DensePoint> map, const PathPrediction& path, double watch_m,
                      double exact_below_m, std::vector<ZonePoint>& out, std::vector<ZonePoint>* corridor_out = nullptr,
                      int threads = 1) const;
  // The retraction corridors: per actuator, the convex hull of its contour over every retraction of
  // the arm and of itself up to corridor_travel_m. Empty when the travel is 0.
  const std::vector<Polygon>& corridors() const { return corridors_; }

  // One point (vehicle frame), exactly: for tests and features.
  struct PointClearance {
    double s_m, y_m, z_m;
    double clearance_m;      // working position, plain
    double clearance_now_m;  // reported pose, plain
    int actuator;
  };
  PointClearance classify(const Eigen::Vector3d& p_m, double curvature_per_m) const;
  // Clearance of a cross-section point (track y, z) at the reported pose, exactly.
  double clearance_now_m(double y_m, double z_m) const;
  // The exact signed distance, contour coordinate and nearest watched contour (actuators, then
  // monitor contours) of a cross-section point at the working position (what the grid approximates).
  struct Exact {
    double distance_m;
    double u_m;
    int contour;
  };
  // hint: the contour likely nearest (the grid's), tried first; the result does not depend on it.
  Exact exact(const Eigen::Vector2d& yz, int hint = -1) const;
  // How far a grid clearance can be from the exact one (bilinear interpolation of a 1-Lipschitz field).
  static constexpr double kGridStep_m = 0.01;
  static constexpr double kGridError_m = kGridStep_m * 0.7072;

  double margin_m() const { return config_.margin_m; }
  const EnvelopeConfig& config() const { return config_; }
  const ArmEnvelope& working() const { return working_; }
  const ArmEnvelope& reported() const { return reported_; }
  // Watched contours: the actuators (0 .. actuators - 1), then the monitor contours.
  int contours() const { return static_cast<int>(frames_.size()); }
  bool is_monitor(int contour) const { return contour >= static_cast<int>(config_.actuators.size()); }
  // Length of each watched contour's coordinate u (ContourFrame::perimeter_m).
  double perimeter_m(int contour) const { return perimeter_m_[static_cast<size_t>(contour)]; }
  // The outward normals of a watched contour's edges that meet coordinate u, at the working position
  // (ContourFrame::edge_normals_at).
  std::array<Eigen::Vector2d, 2> edge_normals_at(int contour, double u_m) const {
    return frames_[static_cast<size_t>(contour)].edge_normals_at(u_m);
  }
  // The corner radius of the contour coordinate (see ContourFrame): 10 cm of u is 11 degrees there.
  static constexpr double kCornerRadius_m = 0.5;
  // The distance grid covers the contours' bounding box grown by this much; farther watch distances
  // fall back to exact distances for every point.
  static constexpr double kGridMargin_m = 0.45;

 private:
  struct Grid;

  EnvelopeConfig config_;
  ArmEnvelope working_;   // retraction 0
  ArmEnvelope reported_;  // at the reported retraction
  bool reported_retracted_ = false;
  std::vector<ContourFrame> frames_;  // watched contours: working actuators, then monitor contours
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> boxes_;  // their bounding boxes
  std::vector<double> perimeter_m_;
  Eigen::Vector2d lo_, hi_;  // bounding box (y, z) of the working contours
  std::unique_ptr<Grid> grid_;
  std::vector<Polygon> corridors_;
  Eigen::Vector2d corridor_lo_ = Eigen::Vector2d::Zero(), corridor_hi_ = Eigen::Vector2d::Zero();
  std::unique_ptr<Grid> corridor_grid_;
};

}  // namespace tg::envelope
