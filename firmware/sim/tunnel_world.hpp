// A virtual tunnel that sensors ray-cast: the lining's cross-section (arcs and straight segments in
// the y-z plane) extruded along the track, and obstacles (boxes, cylinders) placed along it. The
// world frame is the track frame of a straight alignment: x = chainage (metres), y left, z up, origin
// on the track centre line at rail-top level. Pure geometry: no I/O, no clock.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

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

enum class ObstacleShape : uint8_t { kBox, kCylinder };

struct Obstacle {
  int32_t id = 0;
  std::string kind;                  // requirement class, e.g. "raised_object", "cable"
  ObstacleShape shape = ObstacleShape::kBox;
  // Box: centre, half extents along its own axes, rotation world<-box about the track (x) axis.
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d half_extent_m = Eigen::Vector3d::Zero();
  double roll_rad = 0.0;
  // Cylinder: axis from p0 to p1, radius.
  Eigen::Vector3d p0 = Eigen::Vector3d::Zero(), p1 = Eigen::Vector3d::Zero();
  double radius_m = 0.0;
  uint8_t reflectivity = 150;
  // Chainage span, for the along-track index.
  double s_min() const;
  double s_max() const;
};

struct Hit {
  double range_m;
  int32_t obstacle_id;  // 0: the lining
  uint8_t reflectivity;
};

class TunnelWorld {
 public:
  TunnelWorld(CrossSection section, std::vector<Obstacle> obstacles, uint8_t lining_reflectivity = 40);
  // Nearest surface along the ray within max_range_m, if any.
  std::optional<Hit> cast(const Ray& ray, double max_range_m) const;
  const CrossSection& section() const { return section_; }
  const std::vector<Obstacle>& obstacles() const { return obstacles_; }

 private:
  CrossSection section_;
  std::vector<Obstacle> obstacles_;  // sorted by s_min
  double longest_obstacle_m_ = 0.0;
  uint8_t lining_reflectivity_;
};

}  // namespace tg::sim
