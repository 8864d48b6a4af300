#include "tests/unit/risk/synthetic_tunnel.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace tg::risk_test {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// Nearest positive ray parameter of the arch (from inside) or the floor.
double hit_tunnel(const Eigen::Vector3d& o, const Eigen::Vector3d& d, Eigen::Vector3d* normal) {
  const double oy = o.y() - kArchCentreY, oz = o.z() - kArchCentreZ;
  const double a = d.y() * d.y() + d.z() * d.z();
  double best = std::numeric_limits<double>::infinity();
  if (a > 1e-12) {
    const double b = 2 * (oy * d.y() + oz * d.z());
    const double c = oy * oy + oz * oz - kArchRadius * kArchRadius;
    const double disc = b * b - 4 * a * c;
    if (disc >= 0) {
      const double t = (-b + std::sqrt(disc)) / (2 * a);
      const Eigen::Vector3d p = o + t * d;
      if (t > 0 && p.z() > 0) {
        best = t;
        *normal = -Eigen::Vector3d(0, p.y() - kArchCentreY, p.z() - kArchCentreZ).normalized();
      }
    }
  }
  if (d.z() < -1e-9) {
    const double t = -o.z() / d.z();
    if (t > 0 && t < best) {
      best = t;
      *normal = Eigen::Vector3d::UnitZ();
    }
  }
  return best;
}

double hit_box(const Box& b, const Eigen::Vector3d& o, const Eigen::Vector3d& d, Eigen::Vector3d* normal) {
  double t0 = 0, t1 = std::numeric_limits<double>::infinity();
  int axis = -1;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-12) {
      if (o[k] < b.lo[k] || o[k] > b.hi[k]) return std::numeric_limits<double>::infinity();
      continue;
    }
    double ta = (b.lo[k] - o[k]) / d[k], tb = (b.hi[k] - o[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    if (ta > t0) {
      t0 = ta;
      axis = k;
    }
    t1 = std::min(t1, tb);
    if (t0 > t1) return std::numeric_limits<double>::infinity();
  }
  if (axis < 0) return std::numeric_limits<double>::infinity();
  *normal = Eigen::Vector3d::Zero();
  (*normal)[axis] = d[axis] > 0 ? -1 : 1;
  return t0;
}

double hit_bar(const Bar& bar, const Eigen::Vector3d& o, const Eigen::Vector3d& d, Eigen::Vector3d* normal) {
  const double oy = o.y() - bar.p0.y(), oz = o.z() - bar.p0.z();
  const double a = d.y() * d.y() + d.z() * d.z();
  if (a < 1e-12) return std::numeric_limits<double>::infinity();
  const double b = 2 * (oy * d.y() + oz * d.z()), c = oy * oy + oz * oz - bar.radius_m * bar.radius_m;
  const double disc = b * b - 4 * a * c;
  if (disc < 0) return std::numeric_limits<double>::infinity();
  const double t = (-b - std::sqrt(disc)) / (2 * a);
  const Eigen::Vector3d p = o + t * d;
  if (t <= 0 || p.x() < bar.p0.x() || p.x() > bar.p0.x() + bar.length_m) return std::numeric_limits<double>::infinity();
  *normal = Eigen::Vector3d(0, p.y() - bar.p0.y(), p.z() - bar.p0.z()).normalized();
  return t;
}

}  // namespace

std::vector<densify::DensePoint> make_dense_map(const SceneConfig& s) {
  std::vector<densify::DensePoint> out;
  out.reserve(static_cast<size_t>(s.frames * s.points_per_frame));
  std::mt19937_64 rng(s.seed);
  std::uniform_real_distribution<double> u01(0, 1);
  std::normal_distribution<double> gauss(0, 1);
  const double e_ref = 0.8 / (20.0 * 20.0);
  for (int f = 0; f < s.frames; ++f) {
    const double behind_m = s.speed_m_s * 0.1 * f;
    for (int i = 0; i < s.points_per_frame; ++i) {
      const Head& h = s.heads[static_cast<size_t>(i) % s.heads.size()];
      const double az = (u01(rng) - 0.5) * s.fov_h_deg * kDeg, el = (u01(rng) - 0.5) * s.fov_v_deg * kDeg;
      const Eigen::Vector3d local(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      const Eigen::Vector3d d = (Eigen::AngleAxisd(h.yaw_deg * kDeg, Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(-h.pitch_up_deg * kDeg, Eigen::Vector3d::UnitY()) * local)
                                    .normalized();
      const Eigen::Vector3d o = h.origin_m - Eigen::Vector3d(behind_m, 0, 0);
      Eigen::Vector3d n = Eigen::Vector3d::Zero();
      double t = hit_tunnel(o, d, &n);
      double reflectance = 0.16;
      for (const auto& b : s.boxes) {
        Eigen::Vector3d nb = Eigen::Vector3d::Zero();
        const double tb = hit_box(b, o, d, &nb);
        if (tb < t) {
          t = tb;
          n = nb;
          reflectance = 0.6;
        }
      }
      for (const auto& b : s.bars) {
        Eigen::Vector3d nb = Eigen::Vector3d::Zero();
        const double tb = hit_bar(b, o, d, &nb);
        if (tb < t) {
          t = tb;
          n = nb;
          reflectance = 0.6;
        }
      }
      if (!std::isfinite(t) || t > s.max_range_m || t < 0.5) continue;
      const double cos_inc = std::max(std::abs(n.dot(d)), 0.05);
      const double energy = reflectance * cos_inc / (t * t);
      const double sigma = s.range_sigma_m * std::clamp(std::sqrt(e_ref / energy), 0.5, 3.0);
      const Eigen::Vector3d p = o + (t + sigma * gauss(rng)) * d;
      densify::DensePoint dp;
      dp.xyz_m = p.cast<float>();
      dp.age_ns = static_cast<int32_t>(f * 100'000'000);
      dp.reflectivity = static_cast<uint8_t>(reflectance * 255);
      dp.tag = 0;
      dp.head_end = 1;
      dp.frame_slot = static_cast<uint8_t>(f);
      out.push_back(dp);
    }
  }
  return out;
}

std::vector<Eigen::Vector3d> sample_bar_surface(const Eigen::Vector3d& p0, const Eigen::Vector3d& axis, double length_m,
                                                double radius_m, int n, double noise_m, uint64_t seed, bool visible_half_only,
                                                const Eigen::Vector3d& towards) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0, 1);
  std::normal_distribution<double> gauss(0, 1);
  const Eigen::Vector3d a = axis.normalized();
  Eigen::Vector3d e1 = (towards - towards.dot(a) * a);
  if (e1.norm() < 1e-9) e1 = a.unitOrthogonal();
  e1.normalize();
  const Eigen::Vector3d e2 = a.cross(e1);
  std::vector<Eigen::Vector3d> pts;
  while (static_cast<int>(pts.size()) < n) {
    const double phi = (u01(rng) * 2 - 1) * 3.14159265358979323846;
    if (visible_half_only && std::cos(phi) < 0) continue;  // the half facing `towards`
    const double r = radius_m + noise_m * gauss(rng);
    pts.push_back(p0 + a * (u01(rng) * length_m) + r * (std::cos(phi) * e1 + std::sin(phi) * e2));
  }
  return pts;
}

std::vector<Eigen::Vector3d> sample_box_surface(const Eigen::Vector3d& size, int n, double noise_m, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0, 1);
  std::normal_distribution<double> gauss(0, 1);
  const double areas[3] = {size.y() * size.z(), size.x() * size.z(), size.x() * size.y()};
  const double total = areas[0] + areas[1] + areas[2];
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < n; ++i) {
    const double pick = u01(rng) * total;
    const int face = pick < areas[0] ? 0 : (pick < areas[0] + areas[1] ? 1 : 2);
    Eigen::Vector3d p(u01(rng) - 0.5, u01(rng) - 0.5, u01(rng) - 0.5);
    p[face] = u01(rng) < 0.5 ? -0.5 : 0.5;
    p = p.cwiseProduct(size);
    p[face] += noise_m * gauss(rng);
    pts.push_back(p);
  }
  return pts;
}

envelope::EnvelopeConfig demo_envelope() {
  envelope::EnvelopeConfig c;
  auto poly = [](std::initializer_list<double> flat) {
    envelope::Polygon p;
    for (auto it = flat.begin(); it != flat.end(); it += 2) p.emplace_back(*it, *(it + 1));
    return p;
  };
  c.actuators.push_back({"arm", poly({1.0, 4.45, 1.3, 4.45, 1.3, 6.2, 1.0, 6.2}), Eigen::Vector2d(-0.3906, -0.9205).normalized()});
  c.actuators.push_back({"antenna_1",
                         poly({1.989, 6.42, 1.81, 6.595, 1.624, 6.762, 1.432, 6.922, 1.234, 7.074, 1.086, 6.873, 1.811, 6.245}),
                         Eigen::Vector2d(-0.6547, -0.7559).normalized()});
  c.actuators.push_back({"antenna_2",
                         poly({0.413, 7.586, 0.189, 7.697, -0.039, 7.799, -0.271, 7.893, -0.507, 7.976, -0.586, 7.739, 0.297, 7.364}),
                         Eigen::Vector2d(-0.3906, -0.9205).normalized()});
  c.actuators.push_back({"antenna_3",
                         poly({-1.445, 8.211, -1.692, 8.248, -1.941, 8.275, -2.19, 8.292, -2.44, 8.3, -2.442, 8.05, -1.487, 7.965}),
                         Eigen::Vector2d(-0.0888, -0.9961).normalized()});
  c.margin_m = 0.03;
  c.monitor_band_m = 0.08;
  c.zone_near_m = 3;
  c.zone_far_m = 20;
  c.arm_front_x_m = 0.75;
  c.arm_rear_x_m = -0.75;
  return c;
}

}  // namespace tg::risk_test
