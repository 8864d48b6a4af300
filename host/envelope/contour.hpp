// 2-D cross-section contours (vehicle y-z plane) and the signed distance of a point to them:
// negative inside, positive outside. Pure geometry.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <optional>
#include <string>
#include <vector>

namespace tg::envelope {

using Polygon = std::vector<Eigen::Vector2d>;  // vertices (y, z) in metres, either orientation

// Signed distance from p to the polygon's boundary, negative when p is inside.
double signed_distance(const Polygon& polygon, const Eigen::Vector2d& p);

// Axis-aligned bounding box of the polygon's vertices.
struct Box {
  Eigen::Vector2d lo, hi;
};
Box bounding_box(const Polygon& polygon);
// Squared distance from p to the box (0 inside it): a lower bound of the squared distance to anything
// in the box, and p outside the box (> 0) is outside the polygon.
inline double box_distance2(const Box& b, const Eigen::Vector2d& p) {
  const double dy = std::max({b.lo.x() - p.x(), 0.0, p.x() - b.hi.x()});
  const double dz = std::max({b.lo.y() - p.y(), 0.0, p.y() - b.hi.y()});
  return dy * dy + dz * dz;
}

// Why the polygon is not a simple polygon (fewer than 3 vertices, repeated vertex, zero area, or two
// edges that cross), or nothing when it is.
std::optional<std::string> simple_polygon_problem(const Polygon& polygon);

// Where a point lies relative to a contour: its signed distance, and u, the arc length along the
// contour's offset curve at distance offset_m of its nearest boundary point (a convex corner becomes an
// arc of radius offset_m, so that u is continuous around the contour). A surface behind the contour
// (the lining) and what stands out of it towards the contour share u: u is the coordinate along the
// lining, the signed distance the one across it.
class ContourFrame {
 public:
  ContourFrame(const Polygon& polygon, double offset_m);
  struct Coordinates {
    double signed_distance_m;
    double u_m;  // 0 .. perimeter_m()
  };
  Coordinates at(const Eigen::Vector2d& p) const;
  double perimeter_m() const { return perimeter_m_; }
  // The outward unit normals of the edges that meet coordinate u (wrapped into 0 .. perimeter_m()):
  // an edge's own twice, or, within a convex corner's arc, the edge's before it and the edge's after it.
  std::array<Eigen::Vector2d, 2> edge_normals_at(double u_m) const;

 private:
  Polygon v_;                            // counter-clockwise
  std::vector<Eigen::Vector2d> normal_;  // outward normal of edge i (v_[i] -> v_[i+1])
  std::vector<double> length_, fan_rad_, fan_start_u_, edge_start_u_;
  std::vector<double> inv_length2_;  // 1 / length_^2: at() runs over every edge for each point it places
  double offset_m_;
  double perimeter_m_ = 0;
};

}  // namespace tg::envelope
