// 2-D cross-section contours (vehicle y-z plane) and the signed distance of a point to them:
// negative inside, positive outside. Pure geometry.
#pragma once

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace tg::envelope {

using Polygon = std::vector<Eigen::Vector2d>;  // vertices (y, z) in metres, either orientation

// Signed distance from p to the polygon's boundary, negative when p is inside.
double signed_distance(const Polygon& polygon, const Eigen::Vector2d& p);

// Why the polygon is not a simple polygon (fewer than 3 vertices, repeated vertex, zero area, or two
// edges that cross), or nothing when it is.
std::optional<std::string> simple_polygon_problem(const Polygon& polygon);

}  // namespace tg::envelope
