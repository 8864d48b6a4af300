#include "firmware/sim/tunnel_world.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>

#include "firmware/sim/noise.hpp"

namespace tg::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kEps = 1e-9;
constexpr size_t kBlockCacheSize = 24;  // 2.4 km of generated tunnel at the default block length

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

struct PreparedArc {
  Eigen::Vector2d centre;
  double radius_m;
  Eigen::Vector2d start_dir, end_dir;  // unit vectors at the arc's limits
  bool wide;                           // spans more than half a turn
  bool full;                           // spans a whole turn
  bool contains_direction(const Eigen::Vector2d& w) const {
    if (full) return true;
    if (!wide) return cross2(start_dir, w) >= 0 && cross2(w, end_dir) >= 0;
    return !(cross2(end_dir, w) > 0 && cross2(w, start_dir) > 0);
  }
};

struct SectionHit {
  double t;
  Eigen::Vector2d normal;  // (y, z), facing the ray
  size_t element;          // index: arcs, then segments
};

}  // namespace

// Everything a region needs of its world, shared so that a region may outlive a cache eviction.
struct WorldShared {
  CrossSection section;
  std::vector<PreparedArc> arcs;
  std::vector<double> segment_top_z;  // per segment, its highest z
  std::vector<Eigen::Vector2d> polygon;
  Alignment alignment;
  LiningModel lining;
  bool surface_relief = false;

  // Where the ray crosses one contour element (arcs first, then segments), its y shifted by -shift_y
  // (how the curve bends the section away from the local tangent frame), nearer than best_t.
  std::optional<SectionHit> cross_element(size_t e, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double best_t,
                                          double shift_y) const {
    const double oy = o.y() - shift_y;
    const Eigen::Vector2d dv(d.y(), d.z());
    const double a = dv.squaredNorm();
    if (e < arcs.size()) {
      const auto& arc = arcs[e];
      const Eigen::Vector2d ov(oy - arc.centre.x(), o.z() - arc.centre.y());
      const double b = ov.dot(dv);
      const double c = ov.squaredNorm() - arc.radius_m * arc.radius_m;
      const double disc = b * b - a * c;
      if (disc < 0) return std::nullopt;
      const double sq = std::sqrt(disc);
      for (double t : {(-b - sq) / a, (-b + sq) / a}) {
        if (t <= kEps || t >= best_t) continue;
        const Eigen::Vector2d p = ov + t * dv;
        if (!arc.contains_direction(p)) continue;
        Eigen::Vector2d n = p / arc.radius_m;
        if (n.dot(dv) > 0) n = -n;
        return SectionHit{t, n, e};
      }
      return std::nullopt;
    }
    const auto& s = section.segments[e - arcs.size()];
    const Eigen::Vector2d ed = s.b - s.a;
    double den = dv.x() * ed.y() - dv.y() * ed.x();
    if (std::abs(den) < kEps) return std::nullopt;
    const Eigen::Vector2d w(s.a.x() - oy, s.a.y() - o.z());
    double tn = w.x() * ed.y() - w.y() * ed.x(), un = w.x() * dv.y() - w.y() * dv.x();
    if (den < 0) den = -den, tn = -tn, un = -un;
    // t = tn / den and u = un / den, compared without dividing: most rays miss most segments.
    if (tn <= kEps * den || tn >= best_t * den || un < 0 || un > den) return std::nullopt;
    const double t = tn / den;
    Eigen::Vector2d n(-ed.y(), ed.x());
    n.normalize();
    if (n.dot(dv) > 0) n = -n;
    return SectionHit{t, n, e};
  }

  // Nearest contour crossing of the ray over every element.
  std::optional<SectionHit> cast_section(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double max_t,
                                         double shift_y) const {
    std::optional<SectionHit> best;
    if (d.y() * d.y() + d.z() * d.z() < kEps) return best;
    const size_t n = arcs.size() + section.segments.size();
    for (size_t e = 0; e < n; ++e) {
      // A ray climbing from above a segment never meets it (the floor and troughs, for most beams).
      if (e >= arcs.size() && d.z() > 0 && o.z() > segment_top_z[e - arcs.size()]) continue;
      if (auto h = cross_element(e, o, d, best ? best->t : max_t, shift_y)) best = h;
    }
    return best;
  }

  // The lining along a ray in L(s_ref), exact on a curve: the straight-extrusion solution is refined
  // by shifting the section by the curve's lateral offset at the hit until it no longer moves (the
  // element found first, then, should the hit leave it, all of them). shift_y: the final shift.
  std::optional<SectionHit> cast_lining(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double max_t,
                                        double& shift_y) const {
    shift_y = 0.0;
    auto hit = cast_section(o, d, max_t, 0.0);
    if (alignment.straight() || !hit) return hit;
    for (int iter = 0; iter < 8; ++iter) {
      const double next = alignment.lateral_offset_m(o + hit->t * d);
      const bool settled = std::abs(next - shift_y) < 1e-6;
      shift_y = next;
      if (settled) break;
      auto again = cross_element(hit->element, o, d, max_t + 1.0, shift_y);
      hit = again ? again : cast_section(o, d, max_t + 1.0, shift_y);
      if (!hit) return hit;
    }
    if (hit->t >= max_t) return std::nullopt;
    return hit;
  }
};

// ---- Cross-section --------------------------------------------------------------------------------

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

std::vector<Eigen::Vector2d> section_polygon(const CrossSection& section, double max_piece_rad) {
  // Collect every piece as a polyline, then chain them end to end.
  std::vector<std::vector<Eigen::Vector2d>> pieces;
  for (const auto& a : section.arcs) {
    const int n = std::max(1, static_cast<int>(std::ceil((a.end_rad - a.start_rad) / max_piece_rad)));
    std::vector<Eigen::Vector2d> p;
    for (int i = 0; i <= n; ++i) {
      const double ang = a.start_rad + (a.end_rad - a.start_rad) * i / n;
      p.push_back(a.centre + a.radius_m * Eigen::Vector2d(std::cos(ang), std::sin(ang)));
    }
    pieces.push_back(std::move(p));
  }
  for (const auto& s : section.segments) pieces.push_back({s.a, s.b});
  if (pieces.empty()) return {};
  std::vector<Eigen::Vector2d> poly = pieces.front();
  std::list<size_t> remaining;
  for (size_t i = 1; i < pieces.size(); ++i) remaining.push_back(i);
  while (!remaining.empty()) {
    auto best = remaining.begin();
    bool reverse = false;
    double best_d = INFINITY;
    for (auto it = remaining.begin(); it != remaining.end(); ++it) {
      const double d0 = (pieces[*it].front() - poly.back()).norm(), d1 = (pieces[*it].back() - poly.back()).norm();
      if (d0 < best_d) best_d = d0, best = it, reverse = false;
      if (d1 < best_d) best_d = d1, best = it, reverse = true;
    }
    auto p = pieces[*best];
    remaining.erase(best);
    if (reverse) std::reverse(p.begin(), p.end());
    poly.insert(poly.end(), p.begin() + 1, p.end());
  }
  if ((poly.front() - poly.back()).norm() < 1e-9) poly.pop_back();
  return poly;
}

bool inside_section(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& p) {
  bool inside = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const auto& a = poly[i];
    const auto& b = poly[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      inside = !inside;
    }
  }
  return inside;
}

// One octave of value noise (rms 0.370) scaled to the roughness asked for.
double LiningModel::offset_m(const Eigen::Vector3d& p) const {
  double off = 0.0;
  if (roughness_m > 0) {
    const Eigen::Vector3d q = p / roughness_wavelength_m;
    off += roughness_m / 0.370 * value_noise(q, seed);
  }
  if (joint_spacing_m > 0) {
    double u = std::fmod(p.x(), joint_spacing_m);
    if (u < 0) u += joint_spacing_m;
    if (u < 0.5 * joint_width_m || u > joint_spacing_m - 0.5 * joint_width_m) off += joint_depth_m;
  }
  return off;
}

// ---- Region ---------------------------------------------------------------------------------------

std::optional<Hit> WorldRegion::cast(const Ray& ray, double max_range_m) const {
  const WorldShared& w = *shared_;
  const Eigen::Vector3d& o = ray.origin;
  const Eigen::Vector3d& d = ray.direction;
  std::optional<Hit> hit;
  double best = max_range_m;
  double shift_y = 0.0;
  if (auto lin = w.cast_lining(o, d, max_range_m, shift_y)) {
    double t = lin->t;
    const Eigen::Vector3d p = o + t * d;
    Eigen::Vector3d n(0.0, lin->normal.x(), lin->normal.y());
    if (!w.alignment.straight()) {
      // The section's normal is in the track frame at the hit, turned by the curve against L.
      const double phi = p.x() * w.alignment.curvature_per_m();
      n = Eigen::Vector3d(-std::sin(phi) * n.y(), std::cos(phi) * n.y(), n.z());
    }
    int32_t id = 0;
    for (const auto& r : recesses_) {
      if (p.x() < r.x_min || p.x() > r.x_max || !r.contains(p)) continue;
      if (auto exit = r.recess_exit(o, d); exit && exit->t > t) {
        t = exit->t;
        n = exit->normal;
        id = r.obstacle_id;
      }
      break;
    }
    if (w.surface_relief) {
      // Track coordinates of the hit, closely enough for a texture: the arc length differs from the
      // tangent's x by x^3 / 6 R^2 (4 mm at 120 m on R 5000 m).
      const Eigen::Vector3d q = o + t * d;
      t += w.lining.offset_m({s_ref_ + q.x(), q.y() - shift_y, q.z()}) / std::max(std::abs(n.dot(d)), 0.2);
    }
    if (t < max_range_m) {
      best = t;
      hit = Hit{t, id, w.lining.reflectivity, n};
    }
  }
  // Obstacles whose extent along x meets the ray's, up to the current best hit.
  const double xa = o.x(), xb = o.x() + best * d.x();
  const double lo = std::min(xa, xb), hi = std::max(xa, xb);
  auto misses = [&](const Eigen::Vector3d& centre, double radius) {
    const Eigen::Vector3d oc = centre - o;
    const double along = oc.dot(d);
    return along < -radius || along - radius > best || oc.squaredNorm() - along * along > radius * radius;
  };
  auto g = std::lower_bound(groups_.begin(), groups_.end(), lo - longest_x_, [](const Group& a, double x) { return a.x_min < x; });
  for (; g != groups_.end() && g->x_min <= hi; ++g) {
    if (g->x_max < lo || misses(g->sphere_centre, g->sphere_radius)) continue;
    for (uint32_t i = g->begin; i < g->end; ++i) {
      const PlacedPrimitive& q = solids_[i];
      if (misses(q.sphere_centre, q.sphere_radius)) continue;
      if (auto h = q.intersect(o, d); h && h->t < best) {
        best = h->t;
        hit = Hit{h->t, q.obstacle_id, q.reflectivity, h->normal};
      }
    }
  }
  return hit;
}

bool WorldRegion::footprint_touches(const Ray& ray, double t_max, double margin_per_m, double margin_m) const {
  const Eigen::Vector3d& o = ray.origin;
  const Eigen::Vector3d& d = ray.direction;
  const double reach = margin_m + margin_per_m * t_max;
  const double xa = o.x(), xb = o.x() + t_max * d.x();
  const double lo = std::min(xa, xb) - reach, hi = std::max(xa, xb) + reach;
  auto g = std::lower_bound(groups_.begin(), groups_.end(), lo - longest_x_, [](const Group& a, double x) { return a.x_min < x; });
  for (; g != groups_.end() && g->x_min <= hi; ++g) {
    if (g->x_max < lo) continue;
    const double tc = std::clamp((g->sphere_centre - o).dot(d), 0.0, t_max);
    const double r = g->sphere_radius + reach;
    if ((o + tc * d - g->sphere_centre).squaredNorm() > r * r) continue;
    for (uint32_t i = g->begin; i < g->end; ++i)
      if (solids_[i].near_ray(o, d, t_max, margin_per_m, margin_m)) return true;
  }
  for (const auto& r : recesses_) {
    if (r.x_max < lo || r.x_min > hi) continue;
    if (r.near_ray(o, d, t_max, margin_per_m, margin_m)) return true;
  }
  return false;
}

// ---- World ----------------------------------------------------------------------------------------

TunnelWorld::TunnelWorld(CrossSection section, std::vector<Obstacle> obstacles, uint8_t lining_reflectivity)
    : TunnelWorld([&] {
        WorldConfig c;
        c.section = std::move(section);
        c.obstacles = std::move(obstacles);
        c.lining.reflectivity = lining_reflectivity;
        return c;
      }()) {}

TunnelWorld::TunnelWorld(WorldConfig config)
    : explicit_(std::move(config.obstacles)), length_m_(config.length_m), generator_(std::move(config.generator)) {
  auto shared = std::make_shared<WorldShared>();
  shared->section = std::move(config.section);
  for (const auto& a : shared->section.arcs) {
    const double span = a.end_rad - a.start_rad;
    shared->arcs.push_back({a.centre, a.radius_m, {std::cos(a.start_rad), std::sin(a.start_rad)},
                            {std::cos(a.end_rad), std::sin(a.end_rad)}, span > kPi, span >= 2 * kPi - 1e-12});
  }
  for (const auto& sg : shared->section.segments) shared->segment_top_z.push_back(std::max(sg.a.y(), sg.b.y()));
  shared->polygon = sim::section_polygon(shared->section);
  shared->alignment = config.alignment;
  shared->lining = config.lining;
  shared->surface_relief = config.lining.roughness_m > 0 || config.lining.joint_spacing_m > 0;
  shared_ = std::move(shared);
  std::sort(explicit_.begin(), explicit_.end(), [](const Obstacle& a, const Obstacle& b) { return a.s_min() < b.s_min(); });
  for (const auto& o : explicit_) longest_explicit_m_ = std::max(longest_explicit_m_, o.s_max() - o.s_min());
}

TunnelWorld::~TunnelWorld() = default;

const CrossSection& TunnelWorld::section() const { return shared_->section; }
const std::vector<Eigen::Vector2d>& TunnelWorld::section_polygon() const { return shared_->polygon; }
const Alignment& TunnelWorld::alignment() const { return shared_->alignment; }
const LiningModel& TunnelWorld::lining() const { return shared_->lining; }

size_t TunnelWorld::cached_blocks() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return blocks_.size();
}

std::shared_ptr<const std::vector<Obstacle>> TunnelWorld::block(int64_t index) const {
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto it = blocks_.begin(); it != blocks_.end(); ++it) {
    if (it->first != index) continue;
    blocks_.splice(blocks_.begin(), blocks_, it);
    return blocks_.front().second;
  }
  const double b0 = static_cast<double>(index) * generator_->block_m, b1 = b0 + generator_->block_m;
  std::vector<Obstacle> fixed;
  for (const auto& o : explicit_)
    if (o.s_max() >= b0 - 1.0 && o.s_min() <= b1 + 1.0) fixed.push_back(o);
  auto made = std::make_shared<const std::vector<Obstacle>>(generate_block(*generator_, shared_->section, length_m_, index, fixed));
  blocks_.emplace_front(index, made);
  if (blocks_.size() > kBlockCacheSize) blocks_.pop_back();
  return made;
}

std::vector<Obstacle> TunnelWorld::obstacles_between(double s_lo, double s_hi) const {
  std::vector<Obstacle> out;
  auto it = std::lower_bound(explicit_.begin(), explicit_.end(), s_lo - longest_explicit_m_,
                             [](const Obstacle& o, double s) { return o.s_min() < s; });
  for (; it != explicit_.end() && it->s_min() <= s_hi; ++it) {
    if (it->s_max() >= s_lo) out.push_back(*it);
  }
  if (generator_) {
    const double lo = std::max(s_lo, std::max(generator_->from_m, 0.0));
    const double hi = std::min({s_hi, generator_->to_m, length_m_});
    if (hi >= lo) {
      const auto first = static_cast<int64_t>(std::floor(lo / generator_->block_m));
      const auto last = static_cast<int64_t>(std::floor(hi / generator_->block_m));
      for (int64_t b = first; b <= last; ++b) {
        for (const auto& o : *block(b))
          if (o.s_max() >= s_lo && o.s_min() <= s_hi) out.push_back(o);
      }
    }
  }
  std::sort(out.begin(), out.end(), [](const Obstacle& a, const Obstacle& b) { return a.s_min() < b.s_min(); });
  return out;
}

std::shared_ptr<const WorldRegion> TunnelWorld::region(double s_ref, double s_lo, double s_hi) const {
  auto r = std::make_shared<WorldRegion>();
  r->shared_ = shared_;
  r->s_ref_ = s_ref;
  r->s_lo_ = s_lo;
  r->s_hi_ = s_hi;
  constexpr size_t kGroupParts = 8;
  for (const auto& o : obstacles_between(s_lo, s_hi)) {
    std::vector<PlacedPrimitive> parts;
    o.for_each_part([&](const Primitive& p) {
      PlacedPrimitive q = place(p, o.id, o.reflectivity, shared_->alignment, s_ref);
      (p.shape == ObstacleShape::kRecess ? r->recesses_ : parts).push_back(q);
    });
    // Neighbours along the track share a group.
    std::sort(parts.begin(), parts.end(), [](const PlacedPrimitive& a, const PlacedPrimitive& b) { return a.x_min < b.x_min; });
    for (size_t first = 0; first < parts.size(); first += kGroupParts) {
      const size_t last = std::min(parts.size(), first + kGroupParts);
      Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
      for (size_t i = first; i < last; ++i) {
        lo = lo.cwiseMin(parts[i].sphere_centre - Eigen::Vector3d::Constant(parts[i].sphere_radius));
        hi = hi.cwiseMax(parts[i].sphere_centre + Eigen::Vector3d::Constant(parts[i].sphere_radius));
      }
      WorldRegion::Group g{};
      g.sphere_centre = 0.5 * (lo + hi);
      g.sphere_radius = 0;
      for (size_t i = first; i < last; ++i) {
        g.sphere_radius = std::max(g.sphere_radius, (parts[i].sphere_centre - g.sphere_centre).norm() + parts[i].sphere_radius);
      }
      g.x_min = g.sphere_centre.x() - g.sphere_radius;
      g.x_max = g.sphere_centre.x() + g.sphere_radius;
      g.begin = static_cast<uint32_t>(r->solids_.size());
      r->solids_.insert(r->solids_.end(), parts.begin() + static_cast<long>(first), parts.begin() + static_cast<long>(last));
      g.end = static_cast<uint32_t>(r->solids_.size());
      r->groups_.push_back(g);
    }
  }
  std::sort(r->groups_.begin(), r->groups_.end(), [](const WorldRegion::Group& a, const WorldRegion::Group& b) { return a.x_min < b.x_min; });
  for (const auto& g : r->groups_) r->longest_x_ = std::max(r->longest_x_, g.x_max - g.x_min);
  return r;
}

std::optional<Hit> TunnelWorld::cast(const Ray& ray, double max_range_m) const {
  // Cast in the local frame at the ray origin's chainage, where every coordinate stays small.
  const double s_origin = shared_->alignment.track_from_local(0.0, ray.origin).x();
  std::shared_ptr<const WorldRegion> reg;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    reg = last_region_;
  }
  if (!reg || !reg->covers(s_origin - max_range_m - 1, s_origin + max_range_m + 1) || std::abs(reg->s_ref() - s_origin) > 50) {
    reg = region(s_origin, s_origin - max_range_m - 60, s_origin + max_range_m + 60);
    std::lock_guard<std::mutex> lock(mutex_);
    last_region_ = reg;
  }
  const Eigen::Isometry3d map_from_local = shared_->alignment.local_from_track_frame(0.0, reg->s_ref());
  const Ray local{map_from_local.inverse() * ray.origin, map_from_local.linear().transpose() * ray.direction};
  auto hit = reg->cast(local, max_range_m);
  if (hit) hit->normal = map_from_local.linear() * hit->normal;
  return hit;
}

}  // namespace tg::sim
