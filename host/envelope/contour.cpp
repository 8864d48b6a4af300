#include "host/envelope/contour.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tg::envelope {
namespace {

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

double distance_to_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

// Proper or touching intersection of segments ab and cd.
bool segments_intersect(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                        const Eigen::Vector2d& d) {
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
  const double d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
  auto on = [](const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Eigen::Vector2d& r, double c0) {
    return std::abs(c0) < 1e-12 && std::min(p.x(), q.x()) <= r.x() && r.x() <= std::max(p.x(), q.x()) &&
           std::min(p.y(), q.y()) <= r.y() && r.y() <= std::max(p.y(), q.y());
  };
  return on(a, b, c, d1) || on(a, b, d, d2) || on(c, d, a, d3) || on(c, d, b, d4);
}

}  // namespace

double signed_distance(const Polygon& poly, const Eigen::Vector2d& p) {
  double best = std::numeric_limits<double>::infinity();
  bool inside = false;
  const size_t n = poly.size();
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    const auto& a = poly[i];
    const auto& b = poly[j];
    best = std::min(best, distance_to_segment(p, a, b));
    if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      inside = !inside;
    }
  }
  return inside ? -best : best;
}

std::optional<std::string> simple_polygon_problem(const Polygon& poly) {
  const size_t n = poly.size();
  if (n < 3) return "a contour needs at least 3 vertices, it has " + std::to_string(n);
  for (size_t i = 0; i < n; ++i) {
    if ((poly[i] - poly[(i + 1) % n]).norm() < 1e-6) {
      return "vertices " + std::to_string(i) + " and " + std::to_string((i + 1) % n) + " coincide";
    }
  }
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = i + 1; j < n; ++j) {
      if (j == i + 1 || (i == 0 && j == n - 1)) continue;  // neighbours share a vertex
      if (segments_intersect(poly[i], poly[(i + 1) % n], poly[j], poly[(j + 1) % n])) {
        return "edges " + std::to_string(i) + "-" + std::to_string((i + 1) % n) + " and " + std::to_string(j) + "-" +
               std::to_string((j + 1) % n) + " cross (not a simple polygon)";
      }
    }
  }
  double area2 = 0;
  for (size_t i = 0; i < n; ++i) area2 += cross(poly[i], poly[(i + 1) % n]);
  if (std::abs(area2) < 1e-9) return std::string("the contour has zero area");
  return std::nullopt;
}

}  // namespace tg::envelope
