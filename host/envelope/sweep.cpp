#include "host/envelope/sweep.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tg::envelope {
namespace {

// Below this curvature (radius > 10,000 km) the path is a straight line to double precision here.
constexpr double kStraight = 1e-7;

// Lower bound of the distance from p to anything inside the box [lo, hi].
double box_distance(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, const Eigen::Vector2d& p) {
  const double dy = std::max({lo.x() - p.x(), 0.0, p.x() - hi.x()});
  const double dz = std::max({lo.y() - p.y(), 0.0, p.y() - hi.y()});
  return std::sqrt(dy * dy + dz * dz);
}

Eigen::Vector2d polygon_centroid(const Polygon& poly) {
  double area2 = 0;
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const double cr = poly[j].x() * poly[i].y() - poly[i].x() * poly[j].y();
    area2 += cr;
    c += (poly[j] + poly[i]) * cr;
  }
  return c / (3.0 * area2);
}

struct Nearest {
  double distance_m;
  int actuator;
};

// Signed distance to the nearest of the contours, skipping those whose bounding box is farther than
// the best so far (the box distance bounds the distance to the contour from below).
Nearest nearest(const std::vector<Polygon>& contours, const std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>>& boxes,
                const Eigen::Vector2d& p) {
  Nearest best{std::numeric_limits<double>::infinity(), -1};
  for (size_t i = 0; i < contours.size(); ++i) {
    if (box_distance(boxes[i].first, boxes[i].second, p) >= best.distance_m) continue;
    const double d = signed_distance(contours[i], p);
    if (d < best.distance_m) best = {d, static_cast<int>(i)};
  }
  return best;
}

std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> boxes_of(const std::vector<Polygon>& contours) {
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> out;
  for (const auto& c : contours) {
    Eigen::Vector2d lo = c.front(), hi = c.front();
    for (const auto& v : c) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
    out.emplace_back(lo, hi);
  }
  return out;
}

}  // namespace

Eigen::Vector3d track_from_vehicle(const Eigen::Vector3d& p, double kappa) {
  if (std::abs(kappa) < kStraight) return p;
  // Centre of curvature at (0, r); the point is C + (r - y)(sin phi, -cos phi).
  const double r = 1.0 / kappa;
  const double vx = p.x(), vy = p.y() - r;
  const double rho = std::copysign(std::hypot(vx, vy), r);  // = r - y
  const double phi = std::atan2(vx / rho, -vy / rho);
  return {phi * r, r - rho, p.z()};
}

Eigen::Vector3d vehicle_from_track(const Eigen::Vector3d& t, double kappa) {
  if (std::abs(kappa) < kStraight) return t;
  const double r = 1.0 / kappa, phi = t.x() * kappa, rho = r - t.y();
  return {rho * std::sin(phi), r - rho * std::cos(phi), t.z()};
}

std::optional<std::string> retraction_problem(const std::array<int32_t, 4>& r, size_t actuators, int32_t max_mm) {
  // The register map allows -100 mm (an actuator pressed past its working stop) .. max.
  constexpr int32_t kMinMm = -100;
  for (size_t i = 0; i < actuators && i < r.size(); ++i) {
    if (r[i] < kMinMm || r[i] > max_mm) {
      return "reported retraction of actuator " + std::to_string(i) + " is " + std::to_string(r[i]) +
             " mm, outside " + std::to_string(kMinMm) + " .. " + std::to_string(max_mm) + " mm";
    }
  }
  return std::nullopt;
}

SweptEnvelope::SweptEnvelope(EnvelopeConfig config) : config_(std::move(config)), working_(config_), reported_(config_) {
  const auto boxes = boxes_of(working_.posed());
  lo_ = boxes.front().first;
  hi_ = boxes.front().second;
  for (const auto& [lo, hi] : boxes) {
    lo_ = lo_.cwiseMin(lo);
    hi_ = hi_.cwiseMax(hi);
  }
  for (const auto& c : working_.posed()) centroids_.push_back(polygon_centroid(c));
}

void SweptEnvelope::set_reported_retraction_mm(const std::array<int32_t, 4>& r) { reported_.set_retraction_mm(r); }

SweptEnvelope::PointClearance SweptEnvelope::classify(const Eigen::Vector3d& p, double kappa) const {
  const Eigen::Vector3d t = track_from_vehicle(p, kappa);
  const Eigen::Vector2d yz(t.y(), t.z());
  const auto w = working_.clearance(yz);
  return {t.x(), t.y(), t.z(), w.plain_m, reported_.clearance(yz).plain_m, w.actuator};
}

SweepCounters SweptEnvelope::sweep(std::span<const densify::DensePoint> map, const PathPrediction& path, double watch_m,
                                   std::vector<ZonePoint>& out) const {
  SweepCounters n;
  n.points = static_cast<int64_t>(map.size());
  const double kappa = std::abs(path.curvature_per_m) < kStraight ? 0.0 : path.curvature_per_m;
  const bool forward = path.direction >= 0, reverse = path.direction <= 0;
  // Zone in s; x differs from s by at most |kappa| |x| |y| (+ higher orders) near the path: a
  // generous slack keeps the cheap x test conservative, the exact test follows.
  const double front_lo = config_.arm_front_x_m + config_.zone_near_m, front_hi = config_.arm_front_x_m + config_.zone_far_m;
  const double rear_hi = config_.arm_rear_x_m - config_.zone_near_m, rear_lo = config_.arm_rear_x_m - config_.zone_far_m;
  const double y_extent = std::max(std::abs(lo_.x()), std::abs(hi_.x())) + watch_m + 1.0;
  const double slack_x = 0.05 + std::abs(kappa) * (config_.zone_far_m + 2.0) * y_extent * 1.5;
  const double z_lo = lo_.y() - watch_m, z_hi = hi_.y() + watch_m;
  const double y_lo = lo_.x() - watch_m, y_hi = hi_.x() + watch_m;
  const double x_far = config_.zone_far_m + std::max(std::abs(config_.arm_front_x_m), std::abs(config_.arm_rear_x_m)) + 2.0;
  const double slack_y = 0.05 + kappa * kappa * x_far * x_far * y_extent;  // the parabola's error, bounded
  const auto work_boxes = boxes_of(working_.posed());
  const auto now_boxes = boxes_of(reported_.posed());

  for (size_t i = 0; i < map.size(); ++i) {
    const Eigen::Vector3f& pf = map[i].xyz_m;
    if (!pf.allFinite()) {
      ++n.non_finite;
      continue;
    }
    const double x = pf.x(), y = pf.y(), z = pf.z();
    if (z < z_lo || z > z_hi) continue;
    const bool maybe_front = forward && x > front_lo - slack_x && x < front_hi + slack_x;
    const bool maybe_rear = reverse && x < rear_hi + slack_x && x > rear_lo - slack_x;
    if (!maybe_front && !maybe_rear) continue;
    const double y_path = y - 0.5 * kappa * x * x;  // lateral offset from the curving path, 2nd order
    if (y_path < y_lo - slack_y || y_path > y_hi + slack_y) continue;

    const Eigen::Vector3d t = track_from_vehicle({x, y, z}, kappa);
    int8_t dir = 0;
    double ahead = 0;
    if (forward && t.x() >= front_lo && t.x() <= front_hi) {
      dir = 1;
      ahead = t.x() - config_.arm_front_x_m;
    } else if (reverse && t.x() <= rear_hi && t.x() >= rear_lo) {
      dir = -1;
      ahead = config_.arm_rear_x_m - t.x();
    } else {
      continue;
    }
    ++n.ahead;
    const Eigen::Vector2d yz(t.y(), t.z());
    if (box_distance(lo_, hi_, yz) > watch_m) continue;
    const Nearest w = nearest(working_.posed(), work_boxes, yz);
    if (w.distance_m > watch_m) continue;
    ++n.watched;
    const Nearest now = nearest(reported_.posed(), now_boxes, yz);
    out.push_back({static_cast<uint32_t>(i), dir, static_cast<int8_t>(w.actuator), map[i].frame_slot,
                   static_cast<float>(t.x()), static_cast<float>(ahead), static_cast<float>(t.y()),
                   static_cast<float>(t.z()), static_cast<float>(w.distance_m), static_cast<float>(now.distance_m)});
  }
  return n;
}

}  // namespace tg::envelope
