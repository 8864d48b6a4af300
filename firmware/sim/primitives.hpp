// The solids obstacles are made of, described in track coordinates (see alignment.hpp), and the same
// solids placed in a local Cartesian frame for ray casting. An obstacle (one requirement-class object
// with one id: a bolt, a sagging cable, a cantilever) is one primitive or several. Pure geometry.
#pragma once

#include <Eigen/Geometry>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace tg::sim {

class Alignment;

enum class ObstacleShape : uint8_t {
  kBox,       // solid box: centre, half extents along its own axes, roll about the track (x) axis
  kCylinder,  // solid round bar from p0 to p1 (flat ends where capped)
  kArchBand,  // the lining displaced inwards over part of the arch: a change of cross-section
  kRecess,    // space cut out of the lining (a niche): a box whose inside is air, behind the lining
};

// The lining of an arch of radius lining_radius_m (centre (y, z)) displaced inwards by a depth that
// varies linearly from depth_start_m at s_start_m to depth_end_m at s_end_m, over the angles
// start_rad .. end_rad (counter-clockwise from +y, seen looking towards increasing chainage).
struct ArchBand {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double lining_radius_m = 0.0;
  double start_rad = 0.0, end_rad = 0.0;
  double s_start_m = 0.0, s_end_m = 0.0;
  double depth_start_m = 0.0, depth_end_m = 0.0;
  bool face_at_start = false, face_at_end = false;  // a step face closes the band there (no neighbour)
  double depth_at(double s) const {
    const double f = (s - s_start_m) / (s_end_m - s_start_m);
    return depth_start_m + f * (depth_end_m - depth_start_m);
  }
};

struct Primitive {
  ObstacleShape shape = ObstacleShape::kBox;
  // Box and recess: centre (track frame), half extents along the box's own axes, and the rotation
  // track<-box about the track's x axis.
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d half_extent_m = Eigen::Vector3d::Zero();
  double roll_rad = 0.0;
  // Cylinder: axis from p0 to p1 (track frame), radius; a capped end is a flat disc, an uncapped one
  // joins the next piece of a polyline (a sagging cable) and is left open.
  Eigen::Vector3d p0 = Eigen::Vector3d::Zero(), p1 = Eigen::Vector3d::Zero();
  double radius_m = 0.0;
  bool cap0 = true, cap1 = true;
  ArchBand band;

  // Chainage span (conservative) for the along-track index.
  double s_min() const;
  double s_max() const;
};

// One obstacle: its own fields are its first primitive, more_parts the rest (cantilever tubes, the
// pieces of a sagging cable ...). kind is the requirement class, one of obstacle_kinds().
struct Obstacle : Primitive {
  int32_t id = 0;
  std::string kind = "raised_object";
  uint8_t reflectivity = 150;
  std::vector<Primitive> more_parts;

  double s_min() const;
  double s_max() const;
  template <class F>
  void for_each_part(F&& f) const {
    f(static_cast<const Primitive&>(*this));
    for (const auto& p : more_parts) f(p);
  }
};

// The requirement classes, as scenario files name them, in tg::obstacle::CLASS_* order (1..5).
const std::vector<std::string>& obstacle_kinds();
// tg::obstacle::CLASS_* of a kind; 0 (unknown) for anything else.
int8_t obstacle_class(const std::string& kind);

// ---- Analytic truth of a primitive (track frame) ------------------------------------------------

// Signed distance from a track-frame point to the solid (negative inside). Exact for boxes and
// cylinders, a close approximation for arch bands; a recess is treated as its box.
double signed_distance(const Primitive& p, const Eigen::Vector3d& track_point);
// Points on the primitive's surface, at most spacing_m apart (bands: along the arch; along the track
// at most 0.1 m on ramps and 0.5 m where the depth is constant).
std::vector<Eigen::Vector3d> surface_samples(const Primitive& p, double spacing_m);
// Points filling the primitive's volume uniformly (a stratified grid of about n points), for the
// visible volume, centroid and extent of the part inside the tunnel.
std::vector<Eigen::Vector3d> volume_samples(const Primitive& p, int n);
// Analytic volume of the whole primitive, m^3.
double volume_m3(const Primitive& p);
// The primitive's own axes in the track frame (box, recess: rolled about x; round bar: x along its
// axis); identity for an arch band.
Eigen::Matrix3d primitive_axes(const Primitive& p);

// ---- Placed in a local Cartesian frame, for ray casting ------------------------------------------

struct PrimitiveHit {
  double t;                  // along the ray, m
  Eigen::Vector3d normal;    // unit, in the local frame, facing the ray
};

struct PlacedPrimitive {
  ObstacleShape shape = ObstacleShape::kBox;
  int32_t obstacle_id = 0;
  uint8_t reflectivity = 0;
  Eigen::Matrix3d local_from_prim = Eigen::Matrix3d::Identity();  // rotation
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();               // primitive origin in the local frame
  Eigen::Vector3d half = Eigen::Vector3d::Zero();  // box/recess: half extents; cylinder: (half length, radius, radius)
  bool cap0 = true, cap1 = true;
  ArchBand band;                                   // in primitive coordinates: s_* are x, centre as in the track frame
  Eigen::Vector3d sphere_centre = Eigen::Vector3d::Zero();  // bounding sphere, local frame
  double sphere_radius = 0.0;
  double x_min = 0.0, x_max = 0.0;                 // local x extent (conservative)

  // Nearest entry of the ray into the solid (a recess: the far side of its box, seen from inside).
  std::optional<PrimitiveHit> intersect(const Eigen::Vector3d& origin_local, const Eigen::Vector3d& dir_local) const;
  // Exit of the ray from a recess box: where a ray that crossed the lining inside the recess stops.
  std::optional<PrimitiveHit> recess_exit(const Eigen::Vector3d& origin_local, const Eigen::Vector3d& dir_local) const;
  bool contains(const Eigen::Vector3d& p_local) const;  // box/recess only
  // Does the ray pass within margin_m of the solid before range t_max? (Conservative: may say yes
  // when it does not; never no when it does.) Decides whether a beam's footprint needs sampling.
  bool near_ray(const Eigen::Vector3d& origin_local, const Eigen::Vector3d& dir_local, double t_max,
                double margin_per_m, double margin_m) const;
};

// Places a track-frame primitive into the local frame at s_ref.
PlacedPrimitive place(const Primitive& p, int32_t obstacle_id, uint8_t reflectivity, const Alignment& alignment,
                      double s_ref);

}  // namespace tg::sim
