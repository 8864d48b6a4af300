#include "host/features/obb.hpp"

#include <Eigen/Eigenvalues>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <vector>

namespace tg::features {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Median normalised radius below which a cross-section is round: points on the inscribed ellipse
// give 1, points on a rectangle's faces sqrt(1 + u^2) with u uniform in [-1, 1] (median 1.118).
constexpr double kRoundRadius = 1.06;
// A bar or cable: its long axis at least this many times its other extents.
constexpr double kElongation = 2.0;

struct Span {
  double lo, hi;
};

// The points' span along an axis. With many points the extreme 0.5 % on each side are left out: the
// extremes of thousands of noisy points lie several noise sigmas beyond the surface, which for a
// 40 mm bar with 1 mm noise is already 15 % of its volume.
Span span_along(std::span<const Eigen::Vector3d> pts, const Eigen::Vector3d& axis, const Eigen::Vector3d& origin) {
  constexpr size_t kTrimFrom = 200;
  constexpr double kTrim = 0.005;
  if (pts.size() < kTrimFrom) {
    Span s{INFINITY, -INFINITY};
    for (const auto& p : pts) {
      const double t = (p - origin).dot(axis);
      s.lo = std::min(s.lo, t);
      s.hi = std::max(s.hi, t);
    }
    return s;
  }
  std::vector<double> t;
  t.reserve(pts.size());
  for (const auto& p : pts) t.push_back((p - origin).dot(axis));
  const size_t k = static_cast<size_t>(kTrim * static_cast<double>(t.size()));
  std::nth_element(t.begin(), t.begin() + static_cast<long>(k), t.end());
  const double lo = t[k];
  std::nth_element(t.begin(), t.begin() + static_cast<long>(t.size() - 1 - k), t.end());
  return {lo, t[t.size() - 1 - k]};
}

// Orders the axes by extent, largest first, and keeps the frame right-handed.
void order_axes(Eigen::Matrix3d& axes, Eigen::Vector3d& extent) {
  std::array<int, 3> idx{0, 1, 2};
  std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) { return extent[a] > extent[b]; });
  Eigen::Matrix3d a2;
  Eigen::Vector3d e2;
  for (int k = 0; k < 3; ++k) {
    a2.col(k) = axes.col(idx[static_cast<size_t>(k)]);
    e2[k] = extent[idx[static_cast<size_t>(k)]];
  }
  a2.col(2) = a2.col(0).cross(a2.col(1));
  axes = a2;
  extent = e2;
}

// Below this many points the hull costs more than it saves: measured here, qhull took ~150 us for 100
// points and ~330 us for 500, the box search's evaluations (36 to 192 of them) about 1.5-2 us each
// per 100 points.
constexpr size_t kHullFrom = 150;

// Where qhull writes its complaints about degenerate input (answered by using every point).
FILE* qhull_messages() {
  static FILE* sink = std::fopen("/dev/null", "w");
  return sink;
}

// Volume of the min/max box of the points in the frame `axes` (columns).
double box_volume(std::span<const Eigen::Vector3d> pts, const Eigen::Matrix3d& axes) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = Eigen::Vector3d::Constant(-INFINITY);
  for (const auto& p : pts) {
    const Eigen::Vector3d q = axes.transpose() * p;
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  return (hi - lo).prod();
}

// Turns the frame by small rotations about its own axes (those allowed) while the box gets smaller:
// PCA's axes are the box's only when the spread differs clearly between the axes; a 12 x 10 cm
// cross-section leaves them a few degrees off, which costs several percent of volume.
Eigen::Matrix3d refine_axes(std::span<const Eigen::Vector3d> pts, Eigen::Matrix3d axes, const std::array<bool, 3>& allowed) {
  double best = box_volume(pts, axes);
  for (double step_deg : {4.0, 2.0, 1.0, 0.5, 0.25, 0.1}) {
    const double step = step_deg * kPi / 180;
    for (int pass = 0; pass < 4; ++pass) {
      bool improved = false;
      for (int k = 0; k < 3; ++k) {
        if (!allowed[static_cast<size_t>(k)]) continue;
        for (double sign : {1.0, -1.0}) {
          const Eigen::Matrix3d trial = axes * Eigen::AngleAxisd(sign * step, Eigen::Vector3d::Unit(k)).toRotationMatrix();
          const double v = box_volume(pts, trial);
          if (v < best * (1 - 1e-9)) {
            best = v;
            axes = trial;
            improved = true;
          }
        }
      }
      if (!improved) break;
    }
  }
  return axes;
}

}  // namespace

std::vector<Eigen::Vector3d> box_support(std::span<const Eigen::Vector3d> pts) {
  std::vector<Eigen::Vector3d> all(pts.begin(), pts.end());
  if (pts.size() < kHullFrom || qhull_messages() == nullptr) return all;  // no sink: qhull would print to stderr
  std::vector<coordT> coords;
  coords.reserve(3 * pts.size());
  for (const auto& p : pts) coords.insert(coords.end(), {p.x(), p.y(), p.z()});
  qhT qh_storage;
  qhT* qh = &qh_storage;
  qh_zero(qh, qhull_messages());
  char options[] = "qhull";
  const int exit_code = qh_new_qhull(qh, 3, static_cast<int>(pts.size()), coords.data(), False, options, nullptr,
                                     qhull_messages());
  std::vector<Eigen::Vector3d> hull;
  if (exit_code == 0) {
    vertexT* vertex;
    FORALLvertices {
      const int id = qh_pointid(qh, vertex->point);
      if (id >= 0 && static_cast<size_t>(id) < pts.size()) hull.push_back(pts[static_cast<size_t>(id)]);
    }
  }
  qh_freeqhull(qh, !qh_ALL);
  int still_long = 0, total_long = 0;
  qh_memfreeshort(qh, &still_long, &total_long);
  // A flat or collinear cluster has no 3D hull: every point may decide the box.
  return exit_code == 0 && hull.size() >= 4 ? hull : all;
}

OrientedBox fit_box(std::span<const Eigen::Vector3d> pts, std::span<const Eigen::Vector3d> support) {
  OrientedBox b = pca_box(pts);
  if (pts.size() < 4) return b;
  Eigen::Matrix3d axes = refine_axes(support, b.axes, {true, true, true});
  Eigen::Vector3d lo, hi;
  for (int k = 0; k < 3; ++k) {
    const Span s = span_along(pts, axes.col(k), b.centre_m);
    lo[k] = s.lo;
    hi[k] = s.hi;
  }
  b.extent_m = hi - lo;
  b.centre_m += axes * (0.5 * (lo + hi));
  order_axes(axes, b.extent_m);
  b.axes = axes;
  return b;
}

OrientedBox pca_box(std::span<const Eigen::Vector3d> pts) {
  OrientedBox b;
  if (pts.empty()) return b;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : pts) mean += p;
  mean /= static_cast<double>(pts.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : pts) cov += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  Eigen::Matrix3d axes = eig.eigenvectors().rowwise().reverse();  // largest variance first
  Eigen::Vector3d lo, hi;
  for (int k = 0; k < 3; ++k) {
    const Span s = span_along(pts, axes.col(k), mean);
    lo[k] = s.lo;
    hi[k] = s.hi;
  }
  b.extent_m = hi - lo;
  b.centre_m = mean + axes * (0.5 * (lo + hi));
  order_axes(axes, b.extent_m);
  b.axes = axes;
  return b;
}

bool round_cross_section(std::span<const Eigen::Vector2d> uv, double w, double h) {
  if (uv.size() < 5 || w <= 0 || h <= 0) return false;
  std::vector<double> rho;
  rho.reserve(uv.size());
  for (const auto& p : uv) rho.push_back(std::hypot(2 * p.x() / w, 2 * p.y() / h));
  std::nth_element(rho.begin(), rho.begin() + static_cast<long>(rho.size() / 2), rho.end());
  return rho[rho.size() / 2] < kRoundRadius;
}

VolumeEstimate estimate_volume(std::span<const Eigen::Vector3d> pts, std::span<const Eigen::Vector3d> support,
                               const Eigen::Vector3d& lining_normal, double height_m) {
  VolumeEstimate v;
  if (pts.size() < 2) return v;
  Eigen::Matrix3d axes;      // columns: the frame the object is measured in
  Eigen::Vector3d lo, hi;    // its span along them
  int normal_axis = -1;      // the lining normal's column, if on the lining
  Eigen::Vector3d origin;    // the spans are measured from here
  if (lining_normal.squaredNorm() > 0.5) {
    // Frame fixed to the lining: the normal, the points' main direction in the lining's plane, and the third.
    const Eigen::Vector3d n = lining_normal.normalized();
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& p : pts) mean += p;
    mean /= static_cast<double>(pts.size());
    const Eigen::Matrix3d proj = Eigen::Matrix3d::Identity() - n * n.transpose();
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const auto& p : pts) {
      const Eigen::Vector3d q = proj * (p - mean);
      cov += q * q.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    Eigen::Vector3d a1 = eig.eigenvectors().col(2);
    a1 = (a1 - a1.dot(n) * n).normalized();
    axes.col(0) = a1;
    axes.col(1) = n.cross(a1);
    axes.col(2) = n;
    axes = refine_axes(support, axes, {false, false, true});  // turn about the normal only
    normal_axis = 2;
    origin = mean;
    for (int k = 0; k < 3; ++k) {
      const Span s = span_along(pts, axes.col(k), origin);
      lo[k] = s.lo;
      hi[k] = s.hi;
    }
    // The base is the lining, hidden behind the object: the height runs from it to the top.
    lo[2] = std::min(lo[2], hi[2] - std::max(0.0, height_m));
  } else {
    const OrientedBox b = fit_box(pts, support);
    axes = b.axes;
    origin = b.centre_m;
    for (int k = 0; k < 3; ++k) {
      const Span s = span_along(pts, axes.col(k), origin);
      lo[k] = s.lo;
      hi[k] = s.hi;
    }
  }
  const Eigen::Vector3d extent = hi - lo;
  const Eigen::Vector3d centre = 0.5 * (lo + hi);

  // The axis the cross-section is perpendicular to: a bar's long axis; else the lining normal (a bolt's
  // footprint); else the smallest extent.
  int axis = 0;
  for (int k = 1; k < 3; ++k)
    if (extent[k] > extent[axis]) axis = k;
  const int o1 = (axis + 1) % 3, o2 = (axis + 2) % 3;
  const bool elongated = extent[axis] >= kElongation * std::max(extent[o1], extent[o2]);
  if (!elongated) {
    if (normal_axis >= 0) {
      axis = normal_axis;
    } else {
      axis = 0;
      for (int k = 1; k < 3; ++k)
        if (extent[k] < extent[axis]) axis = k;
    }
  }
  const int u = (axis + 1) % 3, w = (axis + 2) % 3;
  std::vector<Eigen::Vector2d> uv;
  uv.reserve(pts.size());
  for (const auto& p : pts) {
    const Eigen::Vector3d q = axes.transpose() * (p - origin);
    uv.emplace_back(q[u] - centre[u], q[w] - centre[w]);
  }
  v.round = round_cross_section(uv, extent[u], extent[w]);
  v.extent_m = extent;
  std::sort(v.extent_m.data(), v.extent_m.data() + 3, std::greater<>());
  v.volume_m3 = extent.prod() * (v.round ? kPi / 4 : 1.0);
  return v;
}

}  // namespace tg::features
