#include "firmware/sim/primitives.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "firmware/sim/alignment.hpp"

namespace tg::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kEps = 1e-9;

Eigen::Matrix3d roll_matrix(double roll_rad) {
  return Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX()).toRotationMatrix();
}

// Angle of (y, z) brought into [start, start + 2 pi).
double angle_from(double y, double z, double start) {
  double a = std::atan2(z, y);
  while (a < start) a += 2 * kPi;
  while (a >= start + 2 * kPi) a -= 2 * kPi;
  return a;
}

double box_sdf(const Eigen::Vector3d& q, const Eigen::Vector3d& h) {
  const Eigen::Vector3d d = q.cwiseAbs() - h;
  return d.cwiseMax(0.0).norm() + std::min(d.maxCoeff(), 0.0);
}

// A right-handed rotation whose x axis is u (unit).
Eigen::Matrix3d frame_with_x(const Eigen::Vector3d& u) {
  const Eigen::Vector3d helper = std::abs(u.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d v = helper.cross(u).normalized();
  const Eigen::Vector3d w = u.cross(v);
  Eigen::Matrix3d m;
  m.col(0) = u;
  m.col(1) = v;
  m.col(2) = w;
  return m;
}

// Closest parameters of two segments p(s) = p0 + s d1 (s in [0, 1]) and q(t) = q0 + t d2 (t in [0, 1]).
void closest_segments(const Eigen::Vector3d& p0, const Eigen::Vector3d& d1, const Eigen::Vector3d& q0,
                      const Eigen::Vector3d& d2, double& s, double& t) {
  const Eigen::Vector3d r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  if (a <= kEps && e <= kEps) {
    s = t = 0;
    return;
  }
  if (a <= kEps) {
    s = 0;
    t = std::clamp(f / e, 0.0, 1.0);
    return;
  }
  const double c = d1.dot(r);
  if (e <= kEps) {
    t = 0;
    s = std::clamp(-c / a, 0.0, 1.0);
    return;
  }
  const double b = d1.dot(d2), denom = a * e - b * b;
  s = denom > kEps ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
  t = (b * s + f) / e;
  if (t < 0) {
    t = 0;
    s = std::clamp(-c / a, 0.0, 1.0);
  } else if (t > 1) {
    t = 1;
    s = std::clamp((b - c) / a, 0.0, 1.0);
  }
}

int steps_for(double length_m, double spacing_m) {
  return std::max(1, static_cast<int>(std::ceil(length_m / spacing_m)));
}

}  // namespace

// ---- Primitive -------------------------------------------------------------------------------------

double Primitive::s_min() const {
  switch (shape) {
    case ObstacleShape::kCylinder: return std::min(p0.x(), p1.x()) - radius_m;
    case ObstacleShape::kArchBand: return std::min(band.s_start_m, band.s_end_m);
    default: return centre.x() - half_extent_m.norm();
  }
}
double Primitive::s_max() const {
  switch (shape) {
    case ObstacleShape::kCylinder: return std::max(p0.x(), p1.x()) + radius_m;
    case ObstacleShape::kArchBand: return std::max(band.s_start_m, band.s_end_m);
    default: return centre.x() + half_extent_m.norm();
  }
}

double Obstacle::s_min() const {
  double s = Primitive::s_min();
  for (const auto& p : more_parts) s = std::min(s, p.s_min());
  return s;
}
double Obstacle::s_max() const {
  double s = Primitive::s_max();
  for (const auto& p : more_parts) s = std::max(s, p.s_max());
  return s;
}

const std::vector<std::string>& obstacle_kinds() {
  static const std::vector<std::string> kinds{"raised_object", "cable", "anchor_section", "catenary_frame",
                                              "cross_section_change"};
  return kinds;
}

int8_t obstacle_class(const std::string& kind) {
  const auto& k = obstacle_kinds();
  for (size_t i = 0; i < k.size(); ++i)
    if (k[i] == kind) return static_cast<int8_t>(i + 1);
  return 0;
}

// ---- Analytic truth -------------------------------------------------------------------------------

double signed_distance(const Primitive& p, const Eigen::Vector3d& x) {
  switch (p.shape) {
    case ObstacleShape::kBox:
    case ObstacleShape::kRecess:
      return box_sdf(roll_matrix(p.roll_rad).transpose() * (x - p.centre), p.half_extent_m);
    case ObstacleShape::kCylinder: {
      const Eigen::Vector3d axis = p.p1 - p.p0;
      const double len = axis.norm();
      const Eigen::Vector3d u = axis / len;
      const Eigen::Vector3d w = x - p.p0;
      const double h = w.dot(u);
      const double radial = (w - h * u).norm();
      const double dx = std::max(-h, h - len), dr = radial - p.radius_m;
      if (dx <= 0 && dr <= 0) return std::max(dx, dr);
      return std::hypot(std::max(dx, 0.0), std::max(dr, 0.0));
    }
    case ObstacleShape::kArchBand: {
      const ArchBand& b = p.band;
      const double y = x.y() - b.centre.x(), z = x.z() - b.centre.y();
      const double rho = std::hypot(y, z);
      const double s = std::clamp(x.x(), b.s_start_m, b.s_end_m);
      const double inner = b.lining_radius_m - b.depth_at(s);
      const double dr = std::max(inner - rho, rho - b.lining_radius_m);
      const double ds = std::max(b.s_start_m - x.x(), x.x() - b.s_end_m);
      const double a = angle_from(y, z, b.start_rad);
      const double da = a <= b.end_rad ? -rho * std::min(a - b.start_rad, b.end_rad - a)
                                       : rho * std::min(a - b.end_rad, b.start_rad + 2 * kPi - a);
      const Eigen::Vector3d d(dr, ds, da);
      return d.cwiseMax(0.0).norm() + std::min(d.maxCoeff(), 0.0);
    }
  }
  return std::numeric_limits<double>::infinity();
}

std::vector<Eigen::Vector3d> surface_samples(const Primitive& p, double spacing) {
  std::vector<Eigen::Vector3d> out;
  switch (p.shape) {
    case ObstacleShape::kBox:
    case ObstacleShape::kRecess: {
      const Eigen::Matrix3d r = roll_matrix(p.roll_rad);
      const Eigen::Vector3d& h = p.half_extent_m;
      for (int axis = 0; axis < 3; ++axis) {
        const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
        const int n1 = steps_for(2 * h[a1], spacing), n2 = steps_for(2 * h[a2], spacing);
        for (int side = -1; side <= 1; side += 2) {
          for (int i = 0; i <= n1; ++i) {
            for (int j = 0; j <= n2; ++j) {
              Eigen::Vector3d q;
              q[axis] = side * h[axis];
              q[a1] = -h[a1] + 2 * h[a1] * i / n1;
              q[a2] = -h[a2] + 2 * h[a2] * j / n2;
              out.push_back(p.centre + r * q);
            }
          }
        }
      }
      break;
    }
    case ObstacleShape::kCylinder: {
      const Eigen::Vector3d axis = p.p1 - p.p0;
      const double len = axis.norm();
      const Eigen::Matrix3d f = frame_with_x(axis / len);
      const int nl = steps_for(len, spacing);
      const int nc = std::max(8, steps_for(2 * kPi * p.radius_m, spacing));
      for (int i = 0; i <= nl; ++i) {
        for (int j = 0; j < nc; ++j) {
          const double a = 2 * kPi * j / nc;
          out.push_back(p.p0 + f * Eigen::Vector3d(len * i / nl, p.radius_m * std::cos(a), p.radius_m * std::sin(a)));
        }
      }
      const int nr = steps_for(p.radius_m, spacing);
      for (int end = 0; end < 2; ++end) {
        if (!(end == 0 ? p.cap0 : p.cap1)) continue;
        for (int k = 0; k < nr; ++k) {
          const double rr = p.radius_m * k / nr;
          const int m = std::max(1, steps_for(2 * kPi * rr, spacing));
          for (int j = 0; j < m; ++j) {
            const double a = 2 * kPi * j / m;
            out.push_back(p.p0 + f * Eigen::Vector3d(end == 0 ? 0.0 : len, rr * std::cos(a), rr * std::sin(a)));
          }
        }
      }
      break;
    }
    case ObstacleShape::kArchBand: {
      const ArchBand& b = p.band;
      const bool ramp = std::abs(b.depth_end_m - b.depth_start_m) > 1e-6;
      const int ns = steps_for(b.s_end_m - b.s_start_m, ramp ? 0.1 : 0.5);
      const int na = steps_for((b.end_rad - b.start_rad) * b.lining_radius_m, spacing);
      for (int i = 0; i <= ns; ++i) {
        const double s = b.s_start_m + (b.s_end_m - b.s_start_m) * i / ns;
        const double inner = b.lining_radius_m - b.depth_at(s);
        for (int j = 0; j <= na; ++j) {
          const double a = b.start_rad + (b.end_rad - b.start_rad) * j / na;
          out.emplace_back(s, b.centre.x() + inner * std::cos(a), b.centre.y() + inner * std::sin(a));
        }
        // The side faces, from the displaced surface out to the lining.
        const int nr = steps_for(b.depth_at(s), spacing);
        for (int k = 1; k <= nr; ++k) {
          const double rr = inner + b.depth_at(s) * k / nr;
          for (double a : {b.start_rad, b.end_rad}) {
            out.emplace_back(s, b.centre.x() + rr * std::cos(a), b.centre.y() + rr * std::sin(a));
          }
        }
      }
      break;
    }
  }
  return out;
}

std::vector<Eigen::Vector3d> volume_samples(const Primitive& p, int n) {
  std::vector<Eigen::Vector3d> out;
  const int m = std::max(2, static_cast<int>(std::round(std::cbrt(static_cast<double>(n)))));
  out.reserve(static_cast<size_t>(m) * m * m);
  auto cell = [m](int i) { return (i + 0.5) / m; };  // stratified centres in (0, 1)
  switch (p.shape) {
    case ObstacleShape::kBox:
    case ObstacleShape::kRecess: {
      const Eigen::Matrix3d r = roll_matrix(p.roll_rad);
      for (int i = 0; i < m; ++i)
        for (int j = 0; j < m; ++j)
          for (int k = 0; k < m; ++k) {
            const Eigen::Vector3d q(2 * cell(i) - 1, 2 * cell(j) - 1, 2 * cell(k) - 1);
            out.push_back(p.centre + r * q.cwiseProduct(p.half_extent_m));
          }
      break;
    }
    case ObstacleShape::kCylinder: {
      const Eigen::Vector3d axis = p.p1 - p.p0;
      const double len = axis.norm();
      const Eigen::Matrix3d f = frame_with_x(axis / len);
      for (int i = 0; i < m; ++i)
        for (int j = 0; j < m; ++j)
          for (int k = 0; k < m; ++k) {
            const double rr = p.radius_m * std::sqrt(cell(j)), a = 2 * kPi * cell(k);
            out.push_back(p.p0 + f * Eigen::Vector3d(len * cell(i), rr * std::cos(a), rr * std::sin(a)));
          }
      break;
    }
    case ObstacleShape::kArchBand: {
      const ArchBand& b = p.band;
      const double big = b.lining_radius_m;
      for (int i = 0; i < m; ++i)
        for (int j = 0; j < m; ++j)
          for (int k = 0; k < m; ++k) {
            const double s = b.s_start_m + (b.s_end_m - b.s_start_m) * cell(i);
            const double inner = big - b.depth_at(s);
            const double rr = std::sqrt(inner * inner + (big * big - inner * inner) * cell(j));
            const double a = b.start_rad + (b.end_rad - b.start_rad) * cell(k);
            out.emplace_back(s, b.centre.x() + rr * std::cos(a), b.centre.y() + rr * std::sin(a));
          }
      break;
    }
  }
  return out;
}

double volume_m3(const Primitive& p) {
  switch (p.shape) {
    case ObstacleShape::kBox:
    case ObstacleShape::kRecess: return 8.0 * p.half_extent_m.prod();
    case ObstacleShape::kCylinder: return kPi * p.radius_m * p.radius_m * (p.p1 - p.p0).norm();
    case ObstacleShape::kArchBand: {
      const ArchBand& b = p.band;
      const double len = b.s_end_m - b.s_start_m, big = b.lining_radius_m;
      const double g0 = big - b.depth_start_m, g1 = big - b.depth_end_m;
      return 0.5 * (b.end_rad - b.start_rad) * (big * big * len - len * (g0 * g0 + g0 * g1 + g1 * g1) / 3.0);
    }
  }
  return 0.0;
}

Eigen::Matrix3d primitive_axes(const Primitive& p) {
  switch (p.shape) {
    case ObstacleShape::kBox:
    case ObstacleShape::kRecess: return roll_matrix(p.roll_rad);
    case ObstacleShape::kCylinder: return frame_with_x((p.p1 - p.p0).normalized());
    case ObstacleShape::kArchBand: break;
  }
  return Eigen::Matrix3d::Identity();
}

// ---- Placement and ray casting ----------------------------------------------------------------------

PlacedPrimitive place(const Primitive& p, int32_t obstacle_id, uint8_t reflectivity, const Alignment& alignment,
                      double s_ref) {
  PlacedPrimitive q;
  q.shape = p.shape;
  q.obstacle_id = obstacle_id;
  q.reflectivity = reflectivity;
  switch (p.shape) {
    case ObstacleShape::kBox:
    case ObstacleShape::kRecess: {
      const Eigen::Isometry3d t = alignment.local_from_track_frame(s_ref, p.centre.x());
      q.origin = t * Eigen::Vector3d(0, p.centre.y(), p.centre.z());
      q.local_from_prim = t.linear() * roll_matrix(p.roll_rad);
      q.half = p.half_extent_m;
      q.sphere_centre = q.origin;
      q.sphere_radius = p.half_extent_m.norm();
      break;
    }
    case ObstacleShape::kCylinder: {
      const Eigen::Vector3d a = alignment.local_from_track(s_ref, p.p0), b = alignment.local_from_track(s_ref, p.p1);
      const double len = (b - a).norm();
      q.origin = 0.5 * (a + b);
      q.local_from_prim = frame_with_x((b - a) / len);
      q.half = Eigen::Vector3d(0.5 * len, p.radius_m, p.radius_m);
      q.cap0 = p.cap0;
      q.cap1 = p.cap1;
      q.sphere_centre = q.origin;
      q.sphere_radius = std::hypot(0.5 * len, p.radius_m);
      break;
    }
    case ObstacleShape::kArchBand: {
      const double s_c = 0.5 * (p.band.s_start_m + p.band.s_end_m);
      const Eigen::Isometry3d t = alignment.local_from_track_frame(s_ref, s_c);
      q.origin = t.translation();
      q.local_from_prim = t.linear();
      q.band = p.band;
      q.band.s_start_m -= s_c;
      q.band.s_end_m -= s_c;
      // Bounding box of the band's cross-section: the arc's end points and any axis extreme inside it.
      const double r_in = p.band.lining_radius_m - std::max(p.band.depth_start_m, p.band.depth_end_m);
      Eigen::Vector2d lo(INFINITY, INFINITY), hi(-INFINITY, -INFINITY);
      auto add = [&](double a) {
        for (double r : {r_in, p.band.lining_radius_m}) {
          const Eigen::Vector2d v = p.band.centre + r * Eigen::Vector2d(std::cos(a), std::sin(a));
          lo = lo.cwiseMin(v);
          hi = hi.cwiseMax(v);
        }
      };
      add(p.band.start_rad);
      add(p.band.end_rad);
      for (int k = -4; k <= 8; ++k) {
        const double a = k * kPi / 2;
        if (a > p.band.start_rad && a < p.band.end_rad) add(a);
      }
      const Eigen::Vector3d c_prim(0.0, 0.5 * (lo.x() + hi.x()), 0.5 * (lo.y() + hi.y()));
      q.sphere_centre = t * c_prim;
      q.sphere_radius = Eigen::Vector3d(0.5 * (p.band.s_end_m - p.band.s_start_m), 0.5 * (hi.x() - lo.x()),
                                        0.5 * (hi.y() - lo.y()))
                            .norm();
      break;
    }
  }
  q.x_min = q.sphere_centre.x() - q.sphere_radius;
  q.x_max = q.sphere_centre.x() + q.sphere_radius;
  return q;
}

namespace {

// Slab test of a ray against a centred box; returns entry and exit parameters and their axes.
bool slab(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& h, double& t0, double& t1,
          int& axis0, int& axis1) {
  t0 = -std::numeric_limits<double>::infinity();
  t1 = std::numeric_limits<double>::infinity();
  axis0 = axis1 = 0;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < kEps) {
      if (std::abs(o[i]) > h[i]) return false;
      continue;
    }
    double ta = (-h[i] - o[i]) / d[i], tb = (h[i] - o[i]) / d[i];
    if (ta > tb) std::swap(ta, tb);
    if (ta > t0) {
      t0 = ta;
      axis0 = i;
    }
    if (tb < t1) {
      t1 = tb;
      axis1 = i;
    }
    if (t0 > t1) return false;
  }
  return true;
}

bool in_arc(double y, double z, double start, double end) { return angle_from(y, z, start) <= end; }

}  // namespace

std::optional<PrimitiveHit> PlacedPrimitive::intersect(const Eigen::Vector3d& o_local, const Eigen::Vector3d& d_local) const {
  const Eigen::Vector3d o = local_from_prim.transpose() * (o_local - origin);
  const Eigen::Vector3d d = local_from_prim.transpose() * d_local;
  auto facing = [&](Eigen::Vector3d n_prim) {
    if (n_prim.dot(d) > 0) n_prim = -n_prim;
    return Eigen::Vector3d(local_from_prim * n_prim.normalized());
  };
  switch (shape) {
    case ObstacleShape::kRecess: return std::nullopt;
    case ObstacleShape::kBox: {
      double t0, t1;
      int a0, a1;
      if (!slab(o, d, half, t0, t1, a0, a1) || t0 <= kEps) return std::nullopt;  // missed, behind, or inside
      return PrimitiveHit{t0, facing(Eigen::Vector3d::Unit(a0))};
    }
    case ObstacleShape::kCylinder: {
      std::optional<PrimitiveHit> best;
      const double r = half.y(), hl = half.x();
      const double a = d.y() * d.y() + d.z() * d.z();
      const double c = o.y() * o.y() + o.z() * o.z() - r * r;
      if (a > kEps && c > 0) {
        const double b = 2 * (o.y() * d.y() + o.z() * d.z());
        const double disc = b * b - 4 * a * c;
        if (disc >= 0) {
          const double t = (-b - std::sqrt(disc)) / (2 * a);
          const double x = o.x() + t * d.x();
          if (t > kEps && std::abs(x) <= hl) {
            best = PrimitiveHit{t, facing(Eigen::Vector3d(0, o.y() + t * d.y(), o.z() + t * d.z()))};
          }
        }
      }
      for (int end = 0; end < 2; ++end) {
        if (!(end == 0 ? cap0 : cap1) || std::abs(d.x()) < kEps) continue;
        const double xe = end == 0 ? -hl : hl;
        const double t = (xe - o.x()) / d.x();
        if (t <= kEps || (best && t >= best->t)) continue;
        const double y = o.y() + t * d.y(), z = o.z() + t * d.z();
        if (y * y + z * z <= r * r) best = PrimitiveHit{t, facing(Eigen::Vector3d::UnitX())};
      }
      return best;
    }
    case ObstacleShape::kArchBand: {
      const ArchBand& b = band;
      const double x0 = b.s_start_m, x1 = b.s_end_m, big = b.lining_radius_m;
      const double k = (b.depth_end_m - b.depth_start_m) / (x1 - x0);
      const double yy = o.y() - b.centre.x(), zz = o.z() - b.centre.y();
      std::optional<PrimitiveHit> best;
      auto take = [&](double t, const Eigen::Vector3d& n) {
        if (t > kEps && (!best || t < best->t)) best = PrimitiveHit{t, facing(n)};
      };
      // Inner (displaced) surface: radius A - B t along the ray.
      const double aa = big - b.depth_start_m - k * (o.x() - x0), bb = k * d.x();
      const double qa = d.y() * d.y() + d.z() * d.z() - bb * bb;
      const double qb = 2 * (yy * d.y() + zz * d.z() + aa * bb);
      const double qc = yy * yy + zz * zz - aa * aa;
      double roots[2];
      int nroots = 0;
      if (std::abs(qa) > kEps) {
        const double disc = qb * qb - 4 * qa * qc;
        if (disc >= 0) {
          const double sq = std::sqrt(disc);
          roots[nroots++] = (-qb - sq) / (2 * qa);
          roots[nroots++] = (-qb + sq) / (2 * qa);
        }
      } else if (std::abs(qb) > kEps) {
        roots[nroots++] = -qc / qb;
      }
      for (int i = 0; i < nroots; ++i) {
        const double t = roots[i];
        const double x = o.x() + t * d.x(), y = yy + t * d.y(), z = zz + t * d.z();
        if (x < x0 || x > x1 || aa - bb * t <= 0 || !in_arc(y, z, b.start_rad, b.end_rad)) continue;
        take(t, Eigen::Vector3d((aa - bb * t) * k, y, z));
      }
      // Side faces (radial planes at the band's angular limits).
      for (double ang : {b.start_rad, b.end_rad}) {
        const Eigen::Vector2d u(std::cos(ang), std::sin(ang)), n(-std::sin(ang), std::cos(ang));
        const double den = n.x() * d.y() + n.y() * d.z();
        if (std::abs(den) < kEps) continue;
        const double t = -(n.x() * yy + n.y() * zz) / den;
        const double x = o.x() + t * d.x();
        if (x < x0 || x > x1) continue;
        const double rho = u.x() * (yy + t * d.y()) + u.y() * (zz + t * d.z());
        if (rho < big - b.depth_at(x) || rho > big) continue;
        take(t, Eigen::Vector3d(0, n.x(), n.y()));
      }
      // Step faces at the ends that have no neighbouring piece.
      for (int end = 0; end < 2; ++end) {
        if (!(end == 0 ? b.face_at_start : b.face_at_end) || std::abs(d.x()) < kEps) continue;
        const double xe = end == 0 ? x0 : x1;
        const double t = (xe - o.x()) / d.x();
        const double y = yy + t * d.y(), z = zz + t * d.z(), rho = std::hypot(y, z);
        if (rho < big - b.depth_at(xe) || rho > big || !in_arc(y, z, b.start_rad, b.end_rad)) continue;
        take(t, Eigen::Vector3d::UnitX());
      }
      return best;
    }
  }
  return std::nullopt;
}

std::optional<PrimitiveHit> PlacedPrimitive::recess_exit(const Eigen::Vector3d& o_local, const Eigen::Vector3d& d_local) const {
  const Eigen::Vector3d o = local_from_prim.transpose() * (o_local - origin);
  const Eigen::Vector3d d = local_from_prim.transpose() * d_local;
  double t0, t1;
  int a0, a1;
  if (!slab(o, d, half, t0, t1, a0, a1) || t1 <= kEps) return std::nullopt;
  Eigen::Vector3d n = Eigen::Vector3d::Unit(a1);
  if (n.dot(d) > 0) n = -n;
  return PrimitiveHit{t1, local_from_prim * n};
}

bool PlacedPrimitive::contains(const Eigen::Vector3d& p_local) const {
  const Eigen::Vector3d q = local_from_prim.transpose() * (p_local - origin);
  return (q.cwiseAbs() - half).maxCoeff() <= 0.0;
}

bool PlacedPrimitive::near_ray(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max, double margin_per_m,
                               double margin_m) const {
  // Closest approach of the ray segment to the bounding sphere first: most primitives end here.
  const double tc = std::clamp((sphere_centre - o).dot(d), 0.0, t_max);
  const double reach = margin_m + margin_per_m * t_max;
  if ((o + tc * d - sphere_centre).squaredNorm() > (sphere_radius + reach) * (sphere_radius + reach)) return false;
  switch (shape) {
    case ObstacleShape::kCylinder: {
      const Eigen::Vector3d axis = local_from_prim.col(0) * (2 * half.x());
      const Eigen::Vector3d a = origin - 0.5 * axis;
      double s, t;
      closest_segments(o, d * t_max, a, axis, s, t);
      const Eigen::Vector3d gap = (o + s * t_max * d) - (a + t * axis);
      return gap.norm() <= half.y() + margin_m + margin_per_m * s * t_max;
    }
    case ObstacleShape::kArchBand:
    case ObstacleShape::kRecess: {
      // Large, flat-faced solids: only their edges mix returns, so look at where the beam ends.
      const Eigen::Vector3d end = local_from_prim.transpose() * (o + t_max * d - origin);
      const double fp = margin_m + margin_per_m * t_max;
      if (shape == ObstacleShape::kRecess) return std::abs(box_sdf(end, half)) <= fp;
      const ArchBand& b = band;
      const double y = end.y() - b.centre.x(), z = end.z() - b.centre.y(), rho = std::hypot(y, z);
      const double a = angle_from(y, z, b.start_rad);
      const double to_side = a <= b.end_rad ? rho * std::min(a - b.start_rad, b.end_rad - a)
                                            : rho * std::min(a - b.end_rad, b.start_rad + 2 * kPi - a);
      double to_end = INFINITY;
      if (b.face_at_start) to_end = std::min(to_end, std::abs(end.x() - b.s_start_m));
      if (b.face_at_end) to_end = std::min(to_end, std::abs(end.x() - b.s_end_m));
      return std::min(to_side, to_end) <= fp + 1.0 * std::max(b.depth_start_m, b.depth_end_m);
    }
    case ObstacleShape::kBox: return true;
  }
  return true;
}

}  // namespace tg::sim
