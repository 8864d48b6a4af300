#include "host/envelope/contour.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tg::envelope {
namespace {

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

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
  // Squared distances, one square root at the end: this runs for every point near the envelope.
  double best2 = std::numeric_limits<double>::infinity();
  bool inside = false;
  const size_t n = poly.size();
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    const Eigen::Vector2d& a = poly[i];
    const Eigen::Vector2d& b = poly[j];
    const Eigen::Vector2d ab = b - a, ap = p - a;
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0 ? std::clamp(ap.dot(ab) / len2, 0.0, 1.0) : 0.0;
    best2 = std::min(best2, (ap - t * ab).squaredNorm());
    if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < ab.x() * (p.y() - a.y()) / ab.y() + a.x()) inside = !inside;
  }
  const double best = std::sqrt(best2);
  return inside ? -best : best;
}

Box bounding_box(const Polygon& poly) {
  Box b{poly.front(), poly.front()};
  for (const auto& v : poly) {
    b.lo = b.lo.cwiseMin(v);
    b.hi = b.hi.cwiseMax(v);
  }
  return b;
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

ContourFrame::ContourFrame(const Polygon& polygon, double offset_m) : v_(polygon), offset_m_(offset_m) {
  const size_t n = v_.size();
  double area2 = 0;
  for (size_t i = 0; i < n; ++i) area2 += cross(v_[i], v_[(i + 1) % n]);
  if (area2 < 0) std::reverse(v_.begin(), v_.end());
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d e = v_[(i + 1) % n] - v_[i];
    length_.push_back(e.norm());
    inv_length2_.push_back(1.0 / (length_.back() * length_.back()));
    normal_.emplace_back(e.y() / length_.back(), -e.x() / length_.back());
  }
  double u = 0;
  for (size_t i = 0; i < n; ++i) {
    // The fan at vertex i turns from the previous edge's normal to this edge's: > 0 at a convex corner.
    const auto& a = normal_[(i + n - 1) % n];
    const auto& b = normal_[i];
    fan_rad_.push_back(std::max(0.0, std::atan2(cross(a, b), a.dot(b))));
    fan_start_u_.push_back(u);
    u += fan_rad_.back() * offset_m_;
    edge_start_u_.push_back(u);
    u += length_[i];
  }
  perimeter_m_ = u;
}

ContourFrame::Coordinates ContourFrame::at(const Eigen::Vector2d& p) const {
  const size_t n = v_.size();
  double best2 = std::numeric_limits<double>::infinity(), best_t = 0;
  size_t best_i = 0;
  bool inside = false;
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& a = v_[i];
    // (not (i + 1) % n: an integer division per edge was most of the time of a point inside a contour)
    const Eigen::Vector2d& b = v_[i + 1 == n ? 0 : i + 1];
    const Eigen::Vector2d ab = b - a, ap = p - a;
    const double t = std::clamp(ap.dot(ab) * inv_length2_[i], 0.0, 1.0);
    const double d2 = (ap - t * ab).squaredNorm();
    if (d2 < best2) {
      best2 = d2;
      best_t = t;
      best_i = i;
    }
    if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < ab.x() * (p.y() - a.y()) / ab.y() + a.x()) inside = !inside;
  }
  const double d = std::sqrt(best2);
  Coordinates c{inside ? -d : d, 0};
  // Outside and nearest a corner: the position within that corner's fan.
  const bool at_start = best_t <= 0.0, at_end = best_t >= 1.0;
  if (!inside && (at_start || at_end) && d > 1e-12) {
    const size_t vi = at_start ? best_i : (best_i + 1) % n;
    const Eigen::Vector2d dir = (p - v_[vi]) / d;
    const auto& from = normal_[(vi + n - 1) % n];
    const double angle = std::clamp(std::atan2(cross(from, dir), from.dot(dir)), 0.0, fan_rad_[vi]);
    c.u_m = fan_start_u_[vi] + angle * offset_m_;
  } else {
    c.u_m = edge_start_u_[best_i] + best_t * length_[best_i];
  }
  return c;
}

std::array<Eigen::Vector2d, 2> ContourFrame::edge_normals_at(double u_m) const {
  const size_t n = v_.size();
  double u = std::fmod(u_m, perimeter_m_);
  if (u < 0) u += perimeter_m_;
  for (size_t i = 0; i < n; ++i) {
    if (u < edge_start_u_[i]) return {normal_[(i + n - 1) % n], normal_[i]};  // vertex i's fan
    if (u < edge_start_u_[i] + length_[i]) return {normal_[i], normal_[i]};
  }
  return {normal_[n - 1], normal_[n - 1]};
}

}  // namespace tg::envelope
