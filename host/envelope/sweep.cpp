#include "host/envelope/sweep.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/parallel.hpp"

namespace tg::envelope {
namespace {

// Below this curvature (radius > 10,000 km) the path is a straight line to double precision here.
constexpr double kStraight = 1e-7;
// The corridors only say "something is in the way": a coarser grid, and a point counts when it may be
// within the margin of one.
constexpr double kCorridorStep_m = 0.02;
constexpr double kCorridorError_m = kCorridorStep_m * 0.7072;
constexpr double kCorridorMargin_m = 0.10;

// Four floats (or their comparison masks) in one register: GCC's and Clang's vector extensions, which
// compile to SSE2 on x86-64 and NEON on aarch64 without target-specific code.
using F4 = float __attribute__((vector_size(16)));
using I4 = int32_t __attribute__((vector_size(16)));

// Lower bound of the distance from p to anything inside the box [lo, hi].
double box_distance(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, const Eigen::Vector2d& p) {
  return std::sqrt(box_distance2({lo, hi}, p));
}

std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> boxes_of(const std::vector<Polygon>& contours) {
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> out;
  for (const auto& c : contours) {
    const Box b = bounding_box(c);
    out.emplace_back(b.lo, b.hi);
  }
  return out;
}

// The counts of a part of the map (all but `points`, which the caller sets).
void add_counts(SweepCounters& into, const SweepCounters& n) {
  into.non_finite += n.non_finite;
  into.ahead += n.ahead;
  into.watched += n.watched;
  into.exact += n.exact;
  into.corridor += n.corridor;
}

// Convex hull (counter-clockwise), Andrew's monotone chain.
Polygon convex_hull(std::vector<Eigen::Vector2d> pts) {
  std::sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  Polygon h(2 * pts.size());
  size_t k = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  for (size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], pts[i - 1]) <= 0) --k;
    h[k++] = pts[i - 1];
  }
  h.resize(k - 1);
  return h;
}

}  // namespace

// The working envelope sampled on nodes (y0 + i h, z0 + j h): signed distance (bilinear between nodes:
// within h / sqrt(2) of the exact value, the field being 1-Lipschitz), nearest actuator and contour
// coordinate (nearest node).
struct SweptEnvelope::Grid {
  static constexpr int kCoarse = 8;  // fine steps per coarse cell
  double h = kGridStep_m;            // node spacing
  double inv_h = 1.0 / kGridStep_m;  // its inverse (two lookups per point: no divisions)
  double y0, z0;
  int ny, nz;
  // A node's three values side by side: a lookup reads the four nodes around the point and takes u and
  // the contour from the nearest of them, so it touches two cache lines instead of four (the grid is
  // 2-3 MB, beyond the cache, and the lining's points visit it in scan order, all round the contours).
  struct Node {
    float distance;
    float u;
    int32_t actuator;
  };
  std::vector<Node> nodes;
  // The smallest node distance of each coarse cell (8 cm): most points of a dense map lie far from the
  // envelope, and one look into this small table (in cache) rejects them.
  int cy = 0, cz = 0;
  std::vector<float> coarse_min;

  void build_coarse() {
    cy = (ny - 1) / kCoarse + 1;
    cz = (nz - 1) / kCoarse + 1;
    coarse_min.assign(static_cast<size_t>(cy) * static_cast<size_t>(cz), INFINITY);
    for (int j = 0; j < nz; ++j) {
      for (int i = 0; i < ny; ++i) {
        const float d = nodes[static_cast<size_t>(j) * static_cast<size_t>(ny) + static_cast<size_t>(i)].distance;
        // A node on a coarse cell's edge belongs to both cells around it.
        for (int cj : {j / kCoarse, (j - 1) / kCoarse}) {
          for (int ci : {i / kCoarse, (i - 1) / kCoarse}) {
            if (ci < 0 || cj < 0 || ci >= cy || cj >= cz) continue;
            float& m = coarse_min[static_cast<size_t>(cj) * static_cast<size_t>(cy) + static_cast<size_t>(ci)];
            m = std::min(m, d);
          }
        }
      }
    }
  }
  // Lower bound of the node distances around the point (infinite off the grid).
  double coarse_bound(double y, double z) const {
    const double fy = (y - y0) * inv_h, fz = (z - z0) * inv_h;
    if (!(fy >= 0 && fz >= 0 && fy < ny - 1 && fz < nz - 1)) return INFINITY;
    const int ci = static_cast<int>(fy) / kCoarse, cj = static_cast<int>(fz) / kCoarse;
    return coarse_min[static_cast<size_t>(cj) * static_cast<size_t>(cy) + static_cast<size_t>(ci)];
  }

  bool lookup(double y, double z, double* d, double* u_m, int* act) const {
    const double fy = (y - y0) * inv_h, fz = (z - z0) * inv_h;
    if (!(fy >= 0 && fz >= 0 && fy < ny - 1 && fz < nz - 1)) return false;
    const int i = static_cast<int>(fy), j = static_cast<int>(fz);
    const double ty = fy - i, tz = fz - j;
    const size_t k = static_cast<size_t>(j) * static_cast<size_t>(ny) + static_cast<size_t>(i);
    const size_t up = static_cast<size_t>(ny);
    *d = (1 - tz) * ((1 - ty) * nodes[k].distance + ty * nodes[k + 1].distance) +
         tz * ((1 - ty) * nodes[k + up].distance + ty * nodes[k + up + 1].distance);
    const size_t nearest = k + (ty >= 0.5 ? 1 : 0) + (tz >= 0.5 ? up : 0);
    *u_m = nodes[nearest].u;
    *act = nodes[nearest].actuator;
    return true;
  }
};

Eigen::Vector3d track_from_vehicle(const Eigen::Vector3d& p, double kappa) {
  if (std::abs(kappa) < kStraight) return p;
  // On a railway curve (radius >= 5000 m) every point of the zone has |u| = |kappa x / (1 - kappa y)|
  // below 0.005: the series of the arc (s = atan(u) / kappa, y = r - |C - p|) to u^8 is exact to
  // 1e-15 m there and needs no atan2 and hypot, which were a third of the sweep on a curve.
  const double w = 1.0 - kappa * p.y(), u = kappa * p.x() / w, u2 = u * u;
  if (u2 < 4e-4) {
    const double s = p.x() / w * (1.0 - u2 * (1.0 / 3 - u2 * (1.0 / 5 - u2 * (1.0 / 7 - u2 / 9))));
    const double y = p.y() - kappa * p.x() * p.x() / w * (0.5 - u2 * (1.0 / 8 - u2 * (1.0 / 16 - u2 * (5.0 / 128 - u2 * 7.0 / 256))));
    return {s, y, p.z()};
  }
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
  std::vector<Polygon> watched = working_.posed();
  for (const auto& m : config_.monitor) watched.push_back(m.contour_m);
  boxes_ = boxes_of(watched);
  lo_ = boxes_.front().first;
  hi_ = boxes_.front().second;
  for (const auto& [lo, hi] : boxes_) {
    lo_ = lo_.cwiseMin(lo);
    hi_ = hi_.cwiseMax(hi);
  }
  for (const auto& c : watched) {
    frames_.emplace_back(c, kCornerRadius_m);
    perimeter_m_.push_back(frames_.back().perimeter_m());
  }
  // The grid: every node's exact distance, once.
  grid_ = std::make_unique<Grid>();
  Grid& g = *grid_;
  g.y0 = lo_.x() - kGridMargin_m;
  g.z0 = lo_.y() - kGridMargin_m;
  g.ny = static_cast<int>(std::ceil((hi_.x() - lo_.x() + 2 * kGridMargin_m) / kGridStep_m)) + 2;
  g.nz = static_cast<int>(std::ceil((hi_.y() - lo_.y() + 2 * kGridMargin_m) / kGridStep_m)) + 2;
  const size_t n = static_cast<size_t>(g.ny) * static_cast<size_t>(g.nz);
  g.nodes.resize(n);
  for (int j = 0; j < g.nz; ++j) {
    for (int i = 0; i < g.ny; ++i) {
      const Exact e = exact({g.y0 + i * kGridStep_m, g.z0 + j * kGridStep_m});
      const size_t k = static_cast<size_t>(j) * static_cast<size_t>(g.ny) + static_cast<size_t>(i);
      g.nodes[k] = {static_cast<float>(e.distance_m), static_cast<float>(e.u_m), e.contour};
    }
  }
  g.build_coarse();

  // The retraction corridors and their (coarser) distance grid.
  if (config_.corridor_travel_m > 0) {
    const double travel = config_.corridor_travel_m;
    const Eigen::Vector2d arm_dir = config_.actuators[0].retract_direction;
    for (size_t a = 0; a < config_.actuators.size(); ++a) {
      std::vector<Eigen::Vector2d> v;
      for (const auto& p : config_.actuators[a].contour_m) {
        for (double ra : {0.0, travel}) {
          v.push_back(p + arm_dir * ra);
          if (a > 0) v.push_back(p + arm_dir * ra + config_.actuators[a].retract_direction * travel);
        }
      }
      corridors_.push_back(convex_hull(std::move(v)));
    }
    const auto cboxes = boxes_of(corridors_);
    corridor_lo_ = cboxes.front().first;
    corridor_hi_ = cboxes.front().second;
    for (const auto& [lo, hi] : cboxes) {
      corridor_lo_ = corridor_lo_.cwiseMin(lo);
      corridor_hi_ = corridor_hi_.cwiseMax(hi);
    }
    corridor_grid_ = std::make_unique<Grid>();
    Grid& c = *corridor_grid_;
    c.h = kCorridorStep_m;
    c.inv_h = 1.0 / kCorridorStep_m;
    c.y0 = corridor_lo_.x() - kCorridorMargin_m;
    c.z0 = corridor_lo_.y() - kCorridorMargin_m;
    c.ny = static_cast<int>(std::ceil((corridor_hi_.x() - corridor_lo_.x() + 2 * kCorridorMargin_m) / c.h)) + 2;
    c.nz = static_cast<int>(std::ceil((corridor_hi_.y() - corridor_lo_.y() + 2 * kCorridorMargin_m) / c.h)) + 2;
    const size_t cn = static_cast<size_t>(c.ny) * static_cast<size_t>(c.nz);
    c.nodes.assign(cn, {0.0f, 0.0f, -1});
    for (int j = 0; j < c.nz; ++j) {
      for (int i = 0; i < c.ny; ++i) {
        const Eigen::Vector2d p(c.y0 + i * c.h, c.z0 + j * c.h);
        double d = INFINITY;
        for (const auto& hull : corridors_) d = std::min(d, signed_distance(hull, p));
        c.nodes[static_cast<size_t>(j) * static_cast<size_t>(c.ny) + static_cast<size_t>(i)].distance = static_cast<float>(d);
      }
    }
    c.build_coarse();
  }
}

SweptEnvelope::~SweptEnvelope() = default;
SweptEnvelope::SweptEnvelope(SweptEnvelope&&) noexcept = default;

SweptEnvelope::Exact SweptEnvelope::exact(const Eigen::Vector2d& yz, int hint) const {
  // The contour a point belongs to: the deepest actuator that holds it (contours may overlap: an
  // antenna drawn over the arm's end, a monitor strip over an antenna's corner, and a point inside an
  // actuator must count against it, never against a strip that is never acted on); otherwise the
  // nearest contour, the lowest index among equals. A total order, so the hint changes only the
  // speed: tried first, a point inside a contour (a lining stepping into the envelope: tens of
  // thousands of points) then rules out every other contour whose box does not hold it.
  Exact best{std::numeric_limits<double>::infinity(), 0, -1};
  const int actuators = static_cast<int>(config_.actuators.size());
  auto holds = [&](int contour, double distance_m) { return contour < actuators && distance_m < 0; };
  auto consider = [&](size_t i) {
    const int ci = static_cast<int>(i);
    const bool before = best.contour >= 0 && ci < best.contour;
    // The box distance bounds the contour's distance from below (squared: no square root per contour).
    const double bound2 = box_distance2({boxes_[i].first, boxes_[i].second}, yz);
    const bool in_best = best.contour >= 0 && holds(best.contour, best.distance_m);
    if (best.contour >= 0 && best.distance_m < 0) {
      if (bound2 > 0) return;                  // outside its box: outside it
      if (ci >= actuators && in_best) return;  // a strip never displaces an actuator
    } else if (best.contour >= 0 && bound2 > 0) {
      const double best2 = best.distance_m * best.distance_m;
      if (before ? bound2 > best2 : bound2 >= best2) return;
    }
    const auto c = frames_[i].at(yz);
    const bool in_c = holds(ci, c.signed_distance_m);
    const bool better = best.contour < 0 || (in_c != in_best ? in_c
                                                             : c.signed_distance_m < best.distance_m ||
                                                                   (before && c.signed_distance_m == best.distance_m));
    if (better) best = {c.signed_distance_m, c.u_m, ci};
  };
  const bool hinted = hint >= 0 && hint < static_cast<int>(frames_.size());
  if (hinted) consider(static_cast<size_t>(hint));
  for (size_t i = 0; i < frames_.size(); ++i) {
    if (!hinted || static_cast<int>(i) != hint) consider(i);
  }
  return best;
}

void SweptEnvelope::set_reported_retraction_mm(const std::array<int32_t, 4>& r) {
  reported_.set_retraction_mm(r);
  reported_retracted_ = std::any_of(r.begin(), r.end(), [](int32_t mm) { return mm != 0; });
}

double SweptEnvelope::clearance_now_m(double y_m, double z_m) const { return reported_.clearance({y_m, z_m}).plain_m; }

SweptEnvelope::PointClearance SweptEnvelope::classify(const Eigen::Vector3d& p, double kappa) const {
  const Eigen::Vector3d t = track_from_vehicle(p, kappa);
  const Eigen::Vector2d yz(t.y(), t.z());
  const auto w = working_.clearance(yz);
  return {t.x(), t.y(), t.z(), w.plain_m, reported_.clearance(yz).plain_m, w.actuator};
}

SweepCounters SweptEnvelope::sweep(std::span<const densify::DensePoint> map, const PathPrediction& path, double watch_m,
                                   double exact_below_m, std::vector<ZonePoint>& out, std::vector<ZonePoint>* corridor_out,
                                   int threads) const {
  SweepCounters total;
  total.points = static_cast<int64_t>(map.size());
  const double kappa = std::abs(path.curvature_per_m) < kStraight ? 0.0 : path.curvature_per_m;
  const bool forward = path.direction >= 0, reverse = path.direction <= 0;
  const bool use_grid = watch_m <= kGridMargin_m - 2 * kGridStep_m;
  // Zone in s; x differs from s by about |kappa x y| near the path: a generous slack keeps the cheap
  // x test conservative, the exact test follows.
  const double front_lo = config_.arm_front_x_m + config_.zone_near_m, front_hi = config_.arm_front_x_m + config_.zone_far_m;
  const double rear_hi = config_.arm_rear_x_m - config_.zone_near_m, rear_lo = config_.arm_rear_x_m - config_.zone_far_m;
  const double y_extent = std::max(std::abs(lo_.x()), std::abs(hi_.x())) + watch_m + 1.0;
  const double x_far = config_.zone_far_m + std::max(std::abs(config_.arm_front_x_m), std::abs(config_.arm_rear_x_m)) + 2.0;
  const double slack_x = 0.05 + std::abs(kappa) * x_far * y_extent * 1.5;
  const double slack_y = kappa == 0.0 ? 0.0 : 0.05 + kappa * kappa * x_far * x_far * y_extent;  // the parabola's error
  const bool corridor = corridor_out && corridor_grid_;
  const double corridor_reach = config_.margin_m + kCorridorError_m;
  Eigen::Vector2d box_lo = lo_.array() - watch_m, box_hi = hi_.array() + watch_m;
  if (corridor) {
    box_lo = box_lo.cwiseMin(Eigen::Vector2d(corridor_lo_.array() - corridor_reach));
    box_hi = box_hi.cwiseMax(Eigen::Vector2d(corridor_hi_.array() + corridor_reach));
  }
  const double z_lo = box_lo.y(), z_hi = box_hi.y();
  const double y_lo = box_lo.x() - slack_y, y_hi = box_hi.x() + slack_y;
  // A point the working zone does not want may still block a retraction.
  auto in_corridor = [&](SweepCounters& n, std::vector<ZonePoint>* dst_corridor, size_t i, const Eigen::Vector3d& t,
                         int8_t dir, double ahead) {
    if (!corridor) return;
    double d = 0, u = 0;
    int act = -1;
    if (!corridor_grid_->lookup(t.y(), t.z(), &d, &u, &act) || d - kCorridorError_m > config_.margin_m) return;
    ++n.corridor;
    dst_corridor->push_back({static_cast<uint32_t>(i), dir, -1, map[i].frame_slot, false, static_cast<float>(t.x()),
                             static_cast<float>(ahead), static_cast<float>(t.y()), static_cast<float>(t.z()), static_cast<float>(d), 0.0f});
  };

  // Most of a map's points lie outside the zone's box: a first pass over a block of points tests that
  // without branches (a point's fate is a coin toss in scan order, which costs mispredicted branches
  // when tested one by one), four points at a time, and keeps the indices of the rest; NaNs fail
  // these tests and are kept, to be counted below. The four-lane form took this pass from 2 ms to
  // under 1 on the benchmark's 240,000 points (one float compare chain per lane was most of it).
  // In float, each bound 1 mm wider than the exact tests below, so that rounding never drops a point.
  constexpr double kWiden = 1e-3;
  const float fz_lo = static_cast<float>(z_lo - kWiden), fz_hi = static_cast<float>(z_hi + kWiden);
  const float fy_lo = static_cast<float>(y_lo - kWiden), fy_hi = static_cast<float>(y_hi + kWiden);
  const float half_kappa = static_cast<float>(0.5 * kappa);
  const float ffront_lo = forward ? static_cast<float>(front_lo - slack_x - kWiden) : INFINITY;
  const float ffront_hi = forward ? static_cast<float>(front_hi + slack_x + kWiden) : -INFINITY;
  const float frear_lo = reverse ? static_cast<float>(rear_lo - slack_x - kWiden) : INFINITY;
  const float frear_hi = reverse ? static_cast<float>(rear_hi + slack_x + kWiden) : -INFINITY;
  constexpr size_t kBlock = 1024;
  // The points [from, to) (whole blocks), appended in map order.
  // The counts go into a local first: the parts' counters lie side by side, and counting into them
  // point by point made the two workers fight over one cache line (a third of a threaded sweep).
  auto scan = [&](size_t from, size_t to, SweepCounters& part, std::vector<ZonePoint>& dst, std::vector<ZonePoint>* dst_corridor) {
    SweepCounters n;
    std::array<uint32_t, kBlock> kept;
    std::array<ZonePoint, kBlock> found;
    for (size_t b0 = from; b0 < to; b0 += kBlock) {
      const size_t b1 = std::min(to, b0 + kBlock);
      size_t nk = 0;
      for (size_t i = b0; i < b1; i += 4) {
        // Four points at a time; a last, partial group repeats its last point in the unused lanes.
        const size_t last = b1 - 1;
        const Eigen::Vector3f& p0 = map[i].xyz_m;
        const Eigen::Vector3f& p1 = map[std::min(i + 1, last)].xyz_m;
        const Eigen::Vector3f& p2 = map[std::min(i + 2, last)].xyz_m;
        const Eigen::Vector3f& p3 = map[std::min(i + 3, last)].xyz_m;
        const F4 px = {p0.x(), p1.x(), p2.x(), p3.x()};
        const F4 pz = {p0.z(), p1.z(), p2.z(), p3.z()};
        const F4 py = F4{p0.y(), p1.y(), p2.y(), p3.y()} - half_kappa * px * px;
        const I4 in = (pz >= fz_lo) & (pz <= fz_hi) & (py >= fy_lo) & (py <= fy_hi) &
                      (((px > ffront_lo) & (px < ffront_hi)) | ((px > frear_lo) & (px < frear_hi)));
        const F4 sum = px + py + pz, zero_if_finite = sum - sum;  // NaN for a NaN or infinite coordinate
        const I4 keep = in | ~(zero_if_finite == zero_if_finite);
        const size_t lanes = std::min<size_t>(4, b1 - i);
        for (size_t k = 0; k < lanes; ++k) {
          kept[nk] = static_cast<uint32_t>(i + k);
          nk += static_cast<size_t>(keep[k] & 1);
        }
      }
      size_t nf = 0;  // of the block's points, those in the zone so far (found), appended to out at its end
      for (size_t k = 0; k < nk; ++k) {
        const size_t i = kept[k];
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
        if (y_path < y_lo || y_path > y_hi) continue;
        // On a curve a cheap look at the approximate cross-section position first: most points are far.
        double d = 0, u = 0;
        int act = -1;
        if (use_grid && grid_->coarse_bound(y_path, z) - kGridError_m - slack_y > watch_m &&
            (!corridor || corridor_grid_->coarse_bound(y_path, z) - kCorridorError_m - slack_y > config_.margin_m)) {
          continue;
        }

        const Eigen::Vector3d t = kappa == 0.0 ? Eigen::Vector3d(x, y, z) : track_from_vehicle({x, y, z}, kappa);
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
        bool is_exact = false;
        if (use_grid) {
          if (!grid_->lookup(t.y(), t.z(), &d, &u, &act) || d - kGridError_m > watch_m) {  // beyond the grid: beyond watch
            in_corridor(n, dst_corridor, i, t, dir, ahead);
            continue;
          }
          if (d - kGridError_m < exact_below_m) {
            const Exact e = exact(yz, act);
            d = e.distance_m;
            u = e.u_m;
            act = e.contour;
            is_exact = true;
          }
        } else {
          if (box_distance(lo_, hi_, yz) > watch_m) {
            in_corridor(n, dst_corridor, i, t, dir, ahead);
            continue;
          }
          const Exact e = exact(yz);
          d = e.distance_m;
          u = e.u_m;
          act = e.contour;
          is_exact = true;
        }
        if (d > watch_m) {
          in_corridor(n, dst_corridor, i, t, dir, ahead);
          continue;
        }
        ++n.watched;
        n.exact += is_exact;
        found[nf++] = {static_cast<uint32_t>(i), dir, static_cast<int8_t>(act), map[i].frame_slot, is_exact,
                       static_cast<float>(t.x()), static_cast<float>(ahead), static_cast<float>(t.y()), static_cast<float>(t.z()),
                       static_cast<float>(d), static_cast<float>(u)};
      }
      dst.insert(dst.end(), found.begin(), found.begin() + static_cast<long>(nf));
    }
    add_counts(part, n);
  };
  // In parts on `threads` workers, each into its own lists, joined in map order: the same lists.
  const size_t blocks = (map.size() + kBlock - 1) / kBlock;
  const size_t parts = std::min(blocks, static_cast<size_t>(std::max(1, threads)));
  if (parts <= 1) {
    scan(0, map.size(), total, out, corridor_out);
    return total;
  }
  // The first part goes straight to the caller's lists.
  std::vector<SweepCounters> part_n(parts);
  std::vector<std::vector<ZonePoint>> part_out(parts), part_corridor(parts);
  parallel_for(parts, threads, [&](size_t k, int) {
    const size_t from = std::min(map.size(), blocks * k / parts * kBlock), to = std::min(map.size(), blocks * (k + 1) / parts * kBlock);
    scan(from, to, part_n[k], k == 0 ? out : part_out[k], !corridor ? nullptr : k == 0 ? corridor_out : &part_corridor[k]);
  });
  for (size_t k = 0; k < parts; ++k) {
    add_counts(total, part_n[k]);
    out.insert(out.end(), part_out[k].begin(), part_out[k].end());
    if (corridor) corridor_out->insert(corridor_out->end(), part_corridor[k].begin(), part_corridor[k].end());
  }
  return total;
}

}  // namespace tg::envelope
