// A virtual tunnel that sensors ray-cast: the lining's cross-section (arcs and straight segments in
// the y-z plane) swept along the track's alignment (straight or a curve, alignment.hpp), with a rough
// lining (relief and construction joints) and obstacles made of primitives (primitives.hpp). Obstacles
// come from the scenario file and, for long tunnels, from a seeded generator that makes them block by
// block along the chainage when a sensor first looks there (a bounded cache: a 10 km tunnel never sits
// in memory whole). Pure geometry: no I/O, no clock; safe to use from several threads.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <list>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "firmware/sim/alignment.hpp"
#include "firmware/sim/obstacle_generator.hpp"
#include "firmware/sim/primitives.hpp"

namespace tg::sim {

struct Ray {
  Eigen::Vector3d origin;
  Eigen::Vector3d direction;  // unit length
};

// One piece of the cross-section contour, in the y-z plane of the track frame.
struct ContourArc {
  Eigen::Vector2d centre;  // (y, z), metres
  double radius_m;
  double start_rad;        // counter-clockwise from +y, seen looking along +x
  double end_rad;          // > start_rad
};
struct ContourSegment {
  Eigen::Vector2d a, b;    // (y, z), metres
};

struct CrossSection {
  std::vector<ContourArc> arcs;
  std::vector<ContourSegment> segments;
};

// The default double-track high-speed-railway section: arch of radius 6.4 m centred 2.5 m to the
// right of this track and 2.0 m above rail top, near-vertical side walls, floor and cable troughs.
CrossSection default_double_track_section();

// The closed contour as a polygon (arcs split into pieces of at most max_piece_rad), counter-clockwise.
std::vector<Eigen::Vector2d> section_polygon(const CrossSection& section, double max_piece_rad = 0.25 * 3.14159265358979 / 180);
// Is the cross-section point (y, z) inside the tunnel (in the air, not in the lining)?
bool inside_section(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& yz);

// The lining's surface: a small relief (value noise) and construction joints (grooves between lining
// rings) move the surface outwards or inwards by offset_m; its reflectivity (Livox scale, 0-255).
struct LiningModel {
  uint8_t reflectivity = 40;
  double roughness_m = 0.0;            // rms of the relief; 0 = a perfect surface
  double roughness_wavelength_m = 0.3;
  double joint_spacing_m = 0.0;        // a joint every this far along the track; 0 = none
  double joint_width_m = 0.02;
  double joint_depth_m = 0.005;
  uint64_t seed = 1;
  // Outward displacement of the surface at a track-frame point (positive = deeper, away from the axis).
  double offset_m(const Eigen::Vector3d& track_point) const;
};

// Everything that makes one world.
struct WorldConfig {
  CrossSection section = default_double_track_section();
  Alignment alignment;
  LiningModel lining;
  double length_m = 1e9;                    // the generator populates [0, length_m] at most
  std::vector<Obstacle> obstacles;          // explicit obstacles (scenario file); any order
  std::optional<GeneratorConfig> generator;  // random obstacles, generated lazily
};

struct Hit {
  double range_m;
  int32_t obstacle_id;                                // 0: the lining
  uint8_t reflectivity;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();   // unit, facing the ray, in the frame of the ray
};

struct WorldShared;

// The part of the world between two chainages, placed in the local Cartesian frame L(s_ref)
// (alignment.hpp). Immutable once built: any number of threads may cast into it.
class WorldRegion {
 public:
  // Nearest surface along a ray given in L(s_ref), within max_range_m.
  std::optional<Hit> cast(const Ray& ray, double max_range_m) const;
  // Could a beam of footprint radius margin_m + margin_per_m * t touch an obstacle (or the edge of a
  // recess or band) before range t_max? When not, one ray is the whole beam.
  bool footprint_touches(const Ray& ray, double t_max, double margin_per_m, double margin_m) const;
  double s_ref() const { return s_ref_; }
  bool covers(double s_lo, double s_hi) const { return s_lo >= s_lo_ && s_hi <= s_hi_; }
  size_t primitive_count() const { return solids_.size() + recesses_.size(); }

 private:
  friend class TunnelWorld;
  std::shared_ptr<const WorldShared> shared_;
  double s_ref_ = 0, s_lo_ = 0, s_hi_ = 0;
  // Solids in groups of neighbouring parts of one obstacle (a cable's pieces, a cantilever's tubes)
  // under one bounding sphere, so that a ray tests a few groups rather than every piece.
  struct Group {
    double x_min, x_max;
    Eigen::Vector3d sphere_centre;
    double sphere_radius;
    uint32_t begin, end;  // parts in solids_
  };
  std::vector<PlacedPrimitive> solids_;  // by group
  std::vector<Group> groups_;            // sorted by x_min
  std::vector<PlacedPrimitive> recesses_;
  double longest_x_ = 0;                 // largest x_max - x_min of the groups, for the index
};

class TunnelWorld {
 public:
  // A straight tunnel with a perfect lining and these obstacles (the foundation's interface).
  TunnelWorld(CrossSection section, std::vector<Obstacle> obstacles, uint8_t lining_reflectivity = 40);
  explicit TunnelWorld(WorldConfig config);
  ~TunnelWorld();
  TunnelWorld(const TunnelWorld&) = delete;
  TunnelWorld& operator=(const TunnelWorld&) = delete;

  // Nearest surface along a ray given in the map frame L(0) (on a straight alignment: the track frame).
  std::optional<Hit> cast(const Ray& ray, double max_range_m) const;
  // The world between chainages s_lo and s_hi, placed in L(s_ref).
  std::shared_ptr<const WorldRegion> region(double s_ref, double s_lo, double s_hi) const;
  // Every obstacle (explicit and generated) whose chainage span meets [s_lo, s_hi], by s_min.
  std::vector<Obstacle> obstacles_between(double s_lo, double s_hi) const;

  const CrossSection& section() const;
  const std::vector<Eigen::Vector2d>& section_polygon() const;
  const std::vector<Obstacle>& obstacles() const { return explicit_; }  // the explicit ones
  const Alignment& alignment() const;
  const LiningModel& lining() const;
  double length_m() const { return length_m_; }
  const std::optional<GeneratorConfig>& generator() const { return generator_; }
  // Generated blocks held in memory now (bounded), for the memory test.
  size_t cached_blocks() const;

 private:
  std::shared_ptr<const std::vector<Obstacle>> block(int64_t index) const;

  std::shared_ptr<const WorldShared> shared_;
  std::vector<Obstacle> explicit_;  // sorted by s_min
  double longest_explicit_m_ = 0;
  double length_m_ = 1e9;
  std::optional<GeneratorConfig> generator_;
  mutable std::mutex mutex_;
  mutable std::list<std::pair<int64_t, std::shared_ptr<const std::vector<Obstacle>>>> blocks_;  // most recent first
  mutable std::shared_ptr<const WorldRegion> last_region_;  // for cast()
};

}  // namespace tg::sim
