#include "firmware/sim/tunnel_world.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>

namespace tg::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kEps = 1e-9;

// Smallest t > kEps where the ray's y-z projection meets the circle, within the arc's angles.
std::optional<double> hit_arc(const Ray& r, const ContourArc& arc) {
  const Eigen::Vector2d o(r.origin.y() - arc.centre.x(), r.origin.z() - arc.centre.y());
  const Eigen::Vector2d d(r.direction.y(), r.direction.z());
  const double a = d.squaredNorm();
  if (a < kEps) return std::nullopt;
  const double b = 2.0 * o.dot(d);
  const double c = o.squaredNorm() - arc.radius_m * arc.radius_m;
  const double disc = b * b - 4 * a * c;
  if (disc < 0) return std::nullopt;
  const double sq = std::sqrt(disc);
  for (double t : {(-b - sq) / (2 * a), (-b + sq) / (2 * a)}) {
    if (t <= kEps) continue;
    const Eigen::Vector2d p = o + t * d;
    double ang = std::atan2(p.y(), p.x());
    while (ang < arc.start_rad) ang += 2 * kPi;
    if (ang <= arc.end_rad) return t;
  }
  return std::nullopt;
}

std::optional<double> hit_segment(const Ray& r, const ContourSegment& s) {
  const Eigen::Vector2d o(r.origin.y(), r.origin.z());
  const Eigen::Vector2d d(r.direction.y(), r.direction.z());
  const Eigen::Vector2d e = s.b - s.a;
  const double den = d.x() * e.y() - d.y() * e.x();
  if (std::abs(den) < kEps) return std::nullopt;
  const Eigen::Vector2d w = s.a - o;
  const double t = (w.x() * e.y() - w.y() * e.x()) / den;
  const double u = (w.x() * d.y() - w.y() * d.x()) / den;
  if (t <= kEps || u < 0 || u > 1) return std::nullopt;
  return t;
}

std::optional<double> hit_box(const Ray& r, const Obstacle& b) {
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(b.roll_rad, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Vector3d o = rot.transpose() * (r.origin - b.centre);
  const Eigen::Vector3d d = rot.transpose() * r.direction;
  double t0 = -std::numeric_limits<double>::infinity(), t1 = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < kEps) {
      if (std::abs(o[i]) > b.half_extent_m[i]) return std::nullopt;
      continue;
    }
    double ta = (-b.half_extent_m[i] - o[i]) / d[i];
    double tb = (b.half_extent_m[i] - o[i]) / d[i];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return std::nullopt;
  }
  if (t0 > kEps) return t0;
  return std::nullopt;  // origin inside or box behind
}

std::optional<double> hit_cylinder(const Ray& r, const Obstacle& c) {
  const Eigen::Vector3d axis = c.p1 - c.p0;
  const double len = axis.norm();
  if (len < kEps) return std::nullopt;
  const Eigen::Vector3d u = axis / len;
  const Eigen::Vector3d w = r.origin - c.p0;
  const Eigen::Vector3d dp = r.direction - r.direction.dot(u) * u;
  const Eigen::Vector3d wp = w - w.dot(u) * u;
  const double a = dp.squaredNorm();
  if (a < kEps) return std::nullopt;
  const double b = 2 * dp.dot(wp);
  const double cc = wp.squaredNorm() - c.radius_m * c.radius_m;
  const double disc = b * b - 4 * a * cc;
  if (disc < 0) return std::nullopt;
  const double t = (-b - std::sqrt(disc)) / (2 * a);
  if (t <= kEps) return std::nullopt;
  const double along = (w + t * r.direction).dot(u);
  if (along < 0 || along > len) return std::nullopt;
  return t;
}

}  // namespace

double Obstacle::s_min() const {
  if (shape == ObstacleShape::kCylinder) return std::min(p0.x(), p1.x()) - radius_m;
  return centre.x() - half_extent_m.norm();
}
double Obstacle::s_max() const {
  if (shape == ObstacleShape::kCylinder) return std::max(p0.x(), p1.x()) + radius_m;
  return centre.x() + half_extent_m.norm();
}

CrossSection default_double_track_section() {
  CrossSection s;
  const Eigen::Vector2d centre(-2.5, 2.0);
  const double r = 6.4;
  // Arch from 10 degrees below the horizontal on the left (y > 0) over the crown to the same on the right.
  const double below = 10.0 * kPi / 180.0;
  s.arcs.push_back({centre, r, -below, kPi + below});
  const Eigen::Vector2d left_foot = centre + r * Eigen::Vector2d(std::cos(-below), std::sin(-below));
  const Eigen::Vector2d right_foot = centre + r * Eigen::Vector2d(std::cos(kPi + below), std::sin(kPi + below));
  // Side walls down to the cable troughs, 0.3 m above rail top; floor (track bed) 0.2 m below rail top.
  const double trough_top = 0.3, floor_z = -0.2, trough_width = 0.6;
  s.segments.push_back({left_foot, {left_foot.x() - 0.05, trough_top}});
  s.segments.push_back({right_foot, {right_foot.x() + 0.05, trough_top}});
  const double ly = left_foot.x() - 0.05, ry = right_foot.x() + 0.05;
  s.segments.push_back({{ly, trough_top}, {ly - trough_width, trough_top}});          // left trough lid
  s.segments.push_back({{ly - trough_width, trough_top}, {ly - trough_width, floor_z}});
  s.segments.push_back({{ry, trough_top}, {ry + trough_width, trough_top}});          // right trough lid
  s.segments.push_back({{ry + trough_width, trough_top}, {ry + trough_width, floor_z}});
  s.segments.push_back({{ly - trough_width, floor_z}, {ry + trough_width, floor_z}});  // track bed
  return s;
}

TunnelWorld::TunnelWorld(CrossSection section, std::vector<Obstacle> obstacles, uint8_t lining_reflectivity)
    : section_(std::move(section)), obstacles_(std::move(obstacles)), lining_reflectivity_(lining_reflectivity) {
  std::sort(obstacles_.begin(), obstacles_.end(), [](const Obstacle& a, const Obstacle& b) { return a.s_min() < b.s_min(); });
  for (const auto& o : obstacles_) longest_obstacle_m_ = std::max(longest_obstacle_m_, o.s_max() - o.s_min());
}

std::optional<Hit> TunnelWorld::cast(const Ray& ray, double max_range_m) const {
  double best = max_range_m;
  std::optional<Hit> hit;
  auto consider = [&](std::optional<double> t, int32_t id, uint8_t refl) {
    if (t && *t < best) {
      best = *t;
      hit = Hit{*t, id, refl};
    }
  };
  for (const auto& a : section_.arcs) consider(hit_arc(ray, a), 0, lining_reflectivity_);
  for (const auto& s : section_.segments) consider(hit_segment(ray, s), 0, lining_reflectivity_);
  // Obstacles whose chainage span meets the ray's span up to the current best hit.
  const double xa = ray.origin.x(), xb = ray.origin.x() + best * ray.direction.x();
  const double lo = std::min(xa, xb), hi = std::max(xa, xb);
  auto first = std::lower_bound(obstacles_.begin(), obstacles_.end(), lo - longest_obstacle_m_,
                                [](const Obstacle& o, double s) { return o.s_min() < s; });
  for (auto it = first; it != obstacles_.end() && it->s_min() <= hi; ++it) {
    if (it->s_max() < lo) continue;
    consider(it->shape == ObstacleShape::kBox ? hit_box(ray, *it) : hit_cylinder(ray, *it), it->id, it->reflectivity);
  }
  return hit;
}

}  // namespace tg::sim
