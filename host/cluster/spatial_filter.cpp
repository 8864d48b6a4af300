#include "host/cluster/spatial_filter.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>

#include "common/config.hpp"
#include "common/select.hpp"

namespace tg::cluster {
namespace {

// The lining near a cell: a plane c = c0 + ds * (s - s0) + du * (u - u0) through its neighbours.
// The plane is not extrapolated beyond the medians it was fitted through (lo_m .. hi_m): at the zone's
// ends a neighbourhood has two rows along the track, a plane through two rows fits a step between them
// exactly, and its slope carried the lining past every cell's median. Beside a catenary frame's plate
// (0.25 m along the track, filling the next row across) the lining at the zone's near edge came out
// 0.12-0.14 m where it lay at 0.10 m, and the lining stood "proud" of itself (a false detection).
struct Lining {
  double c0_m = 0, ds = 0, du = 0, s0_m = 0, u0_m = 0;
  double lo_m = -INFINITY, hi_m = INFINITY;
  double sigma_m = 0;
  bool known = false;
  bool absent = false;  // a face looking away from the lining: none within the window (Cells::faces_lining)
  // Where the model is one plain surface here, it is never taken beyond this (Candidate::lining_surface):
  // its own cell's median, or the highest median the plane went through where the cell holds too few
  // points among plain neighbours; INFINITY where the model is no plain surface.
  double surface_bound_m = INFINITY;
  // Where the lining turns within its own cell: the plane through that cell's own points, the surface
  // there (an index into spatial_filter's own_planes; -1: none). What stands out of the lining is
  // still judged against the neighbourhood's model: taking the own plane for that too dropped a frame's
  // points near the lining from its clusters.
  int32_t own_plane = -1;
  double at(double s_m, double u_m) const { return std::clamp(c0_m + ds * (s_m - s0_m) + du * (u_m - u0_m), lo_m, hi_m); }
};

struct Sample {
  double s, u, c;
  bool used;
};

// Least-squares plane through the used samples; false when they do not span both directions.
bool fit_plane(const std::vector<Sample>& v, double s0, double u0, double* c0, double* ds, double* du) {
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d y = Eigen::Vector3d::Zero();
  for (const auto& x : v) {
    if (!x.used) continue;
    const Eigen::Vector3d r(1, x.s - s0, x.u - u0);
    A += r * r.transpose();
    y += x.c * r;
  }
  if (A(0, 0) < 4) return false;
  // Both directions spanned: the spread of s and of u around their means is not degenerate.
  const double n = A(0, 0);
  const double var_s = A(1, 1) / n - (A(0, 1) / n) * (A(0, 1) / n), var_u = A(2, 2) / n - (A(0, 2) / n) * (A(0, 2) / n);
  if (var_s < 1e-6 || var_u < 1e-6) return false;
  Eigen::LDLT<Eigen::Matrix3d> ldlt(A);
  if (ldlt.info() != Eigen::Success) return false;
  const Eigen::Vector3d sol = ldlt.solve(y);
  if (!sol.allFinite()) return false;
  *c0 = sol[0];
  *ds = sol[1];
  *du = sol[2];
  return true;
}

// The lining where it turns within a cell (beyond an antenna's end the contour's distance to it
// changes 20-30 mm across a 0.10 m cell): a plane through the cell's own points, refitted without
// those out of it by more than 2.5 spreads (a bolt's returns), and its residual spread. False when the
// points do not span both directions or a plane does not describe them (a plate's edge across the
// cell: two levels). res: scratch for the residuals.
bool fit_own_plane(std::vector<Sample>& v, double s0, double u0, double* c0, double* ds, double* du, double* sigma_m,
                   std::vector<float>& res) {
  for (int pass = 0; pass < 2; ++pass) {
    if (!fit_plane(v, s0, u0, c0, ds, du)) return false;
    res.clear();
    for (const auto& x : v) {
      if (x.used) res.push_back(static_cast<float>(std::abs(x.c - (*c0 + *ds * (x.s - s0) + *du * (x.u - u0)))));
    }
    *sigma_m = 1.4826 * kth_smallest(std::span<float>(res), res.size() / 2);
    if (pass == 1) break;
    const double tol = 2.5 * *sigma_m;
    for (auto& x : v) x.used = std::abs(x.c - (*c0 + *ds * (x.s - s0) + *du * (x.u - u0))) <= tol;
  }
  return true;
}

// A plane is never taken beyond the values it was fitted to: a model's [lo_m, hi_m].
void bound_to_used(const std::vector<Sample>& v, Lining* l) {
  l->lo_m = INFINITY;
  l->hi_m = -INFINITY;
  for (const auto& x : v) {
    if (!x.used) continue;
    l->lo_m = std::min(l->lo_m, x.c);
    l->hi_m = std::max(l->hi_m, x.c);
  }
}

// Dense cell index: (direction, watched contour, s bin, u bin).
class Cells {
 public:
  Cells(const envelope::SweptEnvelope& env, const FilterConfig& cfg) : cfg_(cfg) {
    const auto& e = env.config();
    actuators_ = env.contours();
    s_bins_ = static_cast<int>(std::ceil((e.zone_far_m - e.zone_near_m) / cfg.cell_along_m)) + 1;
    near_m_ = e.zone_near_m;
    for (int a = 0; a < actuators_; ++a) {
      perimeter_.push_back(env.perimeter_m(a));
      u_bins_.push_back(std::max(1, static_cast<int>(std::lround(perimeter_.back() / cfg.cell_across_m))));
      u_scale_.push_back(u_bins_.back() / perimeter_.back());
      max_u_ = std::max(max_u_, u_bins_.back());
    }
    // Which cells look at the lining: an actuator's retraction moves it away from the lining, so its
    // edges whose outward normal lies within kFacingAngle of the opposite direction do, and so does a
    // corner's arc beside such an edge. A monitor contour is a strip along the lining: all of it
    // counts (what it watches is only ever proud).
    const double min_cos = std::cos(kFacingAngle_rad);
    faces_.assign(static_cast<size_t>(actuators_ * max_u_), true);
    const int moving = static_cast<int>(e.actuators.size());  // the actuators come first among the contours
    for (int a = 0; a < moving; ++a) {
      const Eigen::Vector2d towards_lining = -e.actuators[static_cast<size_t>(a)].retract_direction.normalized();
      for (int ub = 0; ub < u_bins_[static_cast<size_t>(a)]; ++ub) {
        const auto normals = env.edge_normals_at(a, (ub + 0.5) / u_scale_[static_cast<size_t>(a)]);
        faces_[static_cast<size_t>(a * max_u_ + ub)] = normals[0].dot(towards_lining) >= min_cos || normals[1].dot(towards_lining) >= min_cos;
      }
    }
    inv_along_ = 1.0 / cfg.cell_along_m;
  }
  // How far from the direction towards the lining an edge may look and still look at it. The demo's
  // outer faces look within 4 degrees of it, its inner faces 180 degrees off, and its end faces 95
  // (along the arch), which count: where the lining comes within 20 mm of an antenna (a change of
  // cross-section), its range noise puts lining points beside them, and at 60 degrees the lining
  // itself stood out of a missing lining model there (reported as objects). Its mast's faces look 23,
  // 67, 113 and 157 degrees off.
  static constexpr double kFacingAngle_rad = 100.0 * 3.14159265358979323846 / 180.0;
  // Whether cell (a, ub) of a watched contour looks at the lining (ub wrapped).
  bool faces_lining(int a, int ub) const {
    const int nu = u_bins_[static_cast<size_t>(a)];
    return faces_[static_cast<size_t>(a * max_u_ + ((ub % nu) + nu) % nu)];
  }
  size_t size() const { return static_cast<size_t>(2 * actuators_ * s_bins_ * max_u_); }
  // Multiplications by precomputed inverses: these run for every zone point.
  int s_bin(double ahead_m) const {
    return std::clamp(static_cast<int>(std::floor((ahead_m - near_m_) * inv_along_)), 0, s_bins_ - 1);
  }
  int u_bin(int a, double u_m) const {
    const auto k = static_cast<size_t>(a);
    return std::clamp(static_cast<int>(u_m * u_scale_[k]), 0, u_bins_[k] - 1);
  }
  // A neighbour's cell: u wraps round the contour; -1 when outside (an s bin beyond the ends).
  long index(int dir, int a, int sb, int ub) const {
    if (sb < 0 || sb >= s_bins_) return -1;
    const int nu = u_bins_[static_cast<size_t>(a)];
    return cell(dir, a, sb, ((ub % nu) + nu) % nu);
  }
  // The point's own cell: its bins are in range, so no wrapping (an integer division, per point).
  long index_of(const envelope::ZonePoint& z) const { return cell(z.direction, z.contour, s_bin(z.ahead_m), u_bin(z.contour, z.u_m)); }
  double perimeter(int a) const { return perimeter_[static_cast<size_t>(a)]; }
  int u_bins(int a) const { return u_bins_[static_cast<size_t>(a)]; }

 private:
  // Bins in range.
  long cell(int dir, int a, int sb, int ub) const {
    return ((static_cast<long>(dir > 0 ? 0 : 1) * actuators_ + a) * s_bins_ + sb) * max_u_ + ub;
  }

  const FilterConfig& cfg_;
  int actuators_ = 0, s_bins_ = 0, max_u_ = 0;
  double near_m_ = 0;
  double inv_along_ = 0;
  std::vector<double> perimeter_, u_scale_;
  std::vector<int> u_bins_;
  std::vector<bool> faces_;  // (contour, u bin)
};

}  // namespace

FilterConfig parse_filter_config(config::Node& n) {
  FilterConfig c;
  c.lining_window_m = n.number("lining_window_m", {0.02, 0.4, "m"}, c.lining_window_m);
  c.cell_along_m = n.number("cell_along_m", {0.05, 5, "m"}, c.cell_along_m);
  c.cell_across_m = n.number("cell_across_m", {0.01, 1, "m"}, c.cell_across_m);
  c.nominal_gap_m = n.number("nominal_gap_m", {0.0, 1, "m"}, c.nominal_gap_m);
  c.fallback_sigma_m = n.number("fallback_sigma_m", {0.0, 0.2, "m"}, c.fallback_sigma_m);
  c.surface_sigma_m = n.number("surface_sigma_m", {0.0, 0.2, "m"}, c.surface_sigma_m);
  c.min_cell_points = static_cast<int>(n.integer("min_cell_points", {1, 10000}, c.min_cell_points));
  c.proud_sigmas = n.number("proud_sigmas", {0, 20}, c.proud_sigmas);
  c.min_proud_m = n.number("min_proud_m", {0, 0.5, "m"}, c.min_proud_m);
  c.grow_sigmas = n.number("grow_sigmas", {0, 20}, c.grow_sigmas);
  c.min_grow_m = n.number("min_grow_m", {0, 0.5, "m"}, c.min_grow_m);
  n.finish();
  return c;
}

FilterResult spatial_filter(std::span<const envelope::ZonePoint> zone, const envelope::SweptEnvelope& env, double band_m,
                            const FilterConfig& cfg) {
  FilterResult r;
  const double margin = env.margin_m();
  const Cells cells(env, cfg);
  const size_t n_cells = cells.size();

  // 1. Every zone point near enough the envelope is a sample of whatever surface is there: counting
  // sort of their clearances by cell.
  // Approach-long evidence (densify::kEvidenceSlot) is no sample of the lining: kept for up to 15 s
  // and drifting along the track with the odometry's error, it would lend the model points it no
  // longer stands on; its points are judged against the model of the window's own frames.
  std::vector<int32_t> cell_of(zone.size(), -1);
  size_t occupied = 0;  // cells with a point, the window's or the evidence's (each may ask for its lining)
  std::vector<uint32_t> start(n_cells + 1, 0);
  std::vector<bool> touched(n_cells, false);
  for (size_t i = 0; i < zone.size(); ++i) {
    if (zone[i].clearance_m > cfg.lining_window_m) continue;
    const long c = cells.index_of(zone[i]);
    cell_of[i] = static_cast<int32_t>(c);
    if (!touched[static_cast<size_t>(c)]) {
      touched[static_cast<size_t>(c)] = true;
      ++occupied;
    }
    if (zone[i].frame_slot != densify::kEvidenceSlot) ++start[static_cast<size_t>(c) + 1];
  }
  for (size_t c = 0; c < n_cells; ++c) start[c + 1] += start[c];
  std::vector<float> values(start[n_cells]);
  std::vector<uint32_t> member(start[n_cells]);  // the zone point of each value (a turning cell's own plane)
  std::vector<double> sum_s(n_cells, 0.0), sum_u(n_cells, 0.0);
  {
    std::vector<uint32_t> fill(start.begin(), start.end() - 1);
    for (size_t i = 0; i < zone.size(); ++i) {
      if (cell_of[i] < 0 || zone[i].frame_slot == densify::kEvidenceSlot) continue;
      const auto c = static_cast<size_t>(cell_of[i]);
      member[fill[c]] = static_cast<uint32_t>(i);
      values[fill[c]++] = zone[i].clearance_m;
      sum_s[c] += zone[i].s_m;
      sum_u[c] += zone[i].u_m;
    }
  }

  // 2. Per cell: median and MAD of the clearances (computed when a band point asks for its cell).
  struct Stat {
    float median_m, sigma_m, s_m, u_m;
    bool done;
  };
  std::vector<Stat> stat(n_cells, Stat{0, 0, 0, 0, false});
  auto cell_stat = [&](size_t c) -> const Stat& {
    Stat& st = stat[c];
    if (st.done) return st;
    st.done = true;
    const uint32_t b = start[c], e = start[c + 1], n = e - b;
    if (static_cast<int>(n) < cfg.min_cell_points || n == 0) return st;
    const std::span<float> v(values.data() + b, n);
    st.median_m = kth_smallest(v, n / 2);
    // The cell's values are not needed again: their deviations replace them.
    for (float& x : v) x = std::abs(x - st.median_m);
    st.sigma_m = 1.4826f * kth_smallest(v, n / 2);
    st.s_m = static_cast<float>(sum_s[c] / n);
    st.u_m = static_cast<float>(sum_u[c] / n);
    ++r.lining_cells;
    return st;
  };
  auto known = [&](size_t c) { return static_cast<int>(start[c + 1] - start[c]) >= cfg.min_cell_points; };

  // 3. The lining of a cell: a plane through the medians of its 3 x 3 neighbourhood (the lining's
  // distance to the contour changes quickly near the contour's corners), fitted again without the
  // cells that stand out of it (an object filling a cell); the median where no plane is defined.
  // Only the cells of band points are asked for (a few thousand of some 30,000): a slot per cell, and
  // the linings themselves side by side (building 30,000 of them took a fifth of the filter's time).
  // Every cell asked for holds a point, so the reserve is never outgrown and references stay valid.
  std::vector<int32_t> lining_slot(n_cells, -1);
  std::vector<Lining> linings;
  linings.reserve(occupied);
  std::vector<Lining> own_planes;  // Lining::own_plane
  own_planes.reserve(occupied);
  std::vector<Sample> samples;
  std::vector<float> meds, sigmas;
  // ci: the point's cell (cell_of). kFarCells: how far along the track (and 2 cells across) a
  // neighbourhood with too few points borrows the lining.
  constexpr int kFarCells = 4;
  // A turning cell's own plane needs this many points (three parameters and a spread).
  constexpr int kOwnPlanePoints = 12;
  auto lining_at = [&](const envelope::ZonePoint& z, size_t ci) -> const Lining& {
    int32_t& slot = lining_slot[ci];
    if (slot >= 0) return linings[static_cast<size_t>(slot)];
    slot = static_cast<int32_t>(linings.size());
    Lining& l = linings.emplace_back();
    const int dir = z.direction, a = z.contour, sb = cells.s_bin(z.ahead_m), ub = cells.u_bin(a, z.u_m);
    if (!cells.faces_lining(a, ub)) {
      // Whatever lies near a face looking away from the lining is not the lining: an anchor's wires
      // off an antenna's inner face filled its cells, became their "lining", and stood out of it by
      // less than 15 mm (classed as the lining itself, and their blended returns as objects).
      l.c0_m = l.lo_m = l.hi_m = cfg.lining_window_m;
      l.sigma_m = cfg.fallback_sigma_m;
      l.known = l.absent = true;
      return l;
    }
    const double perimeter = cells.perimeter(a);
    const double u0 = (ub + 0.5) * perimeter / cells.u_bins(a);
    samples.clear();
    meds.clear();
    sigmas.clear();
    bool all_plain = true;       // every cell of the neighbourhood one plain surface (surface_sigma_m)
    bool plane_fitted = false;
    for (int ds = -1; ds <= 1; ++ds) {
      for (int du = -1; du <= 1; ++du) {
        const long c = cells.index(dir, a, sb + ds, ub + du);
        if (c < 0 || !known(static_cast<size_t>(c)) || !cells.faces_lining(a, ub + du)) continue;
        const Stat& st = cell_stat(static_cast<size_t>(c));
        double u = st.u_m;  // unwrapped across u = 0
        if (u - u0 > 0.5 * perimeter) u -= perimeter;
        if (u0 - u > 0.5 * perimeter) u += perimeter;
        samples.push_back({st.s_m, u, st.median_m, true});
        all_plain = all_plain && st.sigma_m <= cfg.surface_sigma_m;
        meds.push_back(st.median_m);
        sigmas.push_back(st.sigma_m);
      }
    }
    // Far ahead, where the beams are sparse, a neighbourhood may hold too few points: the lining a few
    // cells further along the track (it changes slowly along it) says more than the nominal gap,
    // which a narrowed section makes wrong by centimetres (its lining then stood "proud" of it).
    const bool far = meds.empty();
    for (int ds = -kFarCells; far && ds <= kFarCells; ++ds) {
      for (int du = -2; du <= 2; ++du) {
        const long c = cells.index(dir, a, sb + ds, ub + du);
        if (c < 0 || !known(static_cast<size_t>(c)) || !cells.faces_lining(a, ub + du)) continue;
        const Stat& st = cell_stat(static_cast<size_t>(c));
        meds.push_back(st.median_m);
        sigmas.push_back(st.sigma_m);
      }
    }
    if (meds.empty()) return l;  // unknown
    const double sigma = kth_smallest(std::span<float>(sigmas), sigmas.size() / 2);
    const double s0 = z.s_m;
    l = {kth_smallest(std::span<float>(meds), meds.size() / 2), 0, 0, s0, u0};
    l.sigma_m = sigma;
    l.known = true;
    double c0, gs, gu;
    if (samples.size() >= 4 && fit_plane(samples, s0, u0, &c0, &gs, &gu)) {
      const double tol = std::max(3.0 * sigma, cfg.min_proud_m);
      int dropped = 0;
      for (auto& x : samples) {
        if (std::abs(x.c - (c0 + gs * (x.s - s0) + gu * (x.u - u0))) > tol) {
          x.used = false;
          ++dropped;
        }
      }
      if (dropped == 0 || fit_plane(samples, s0, u0, &c0, &gs, &gu)) {
        plane_fitted = true;
        l.c0_m = c0;
        l.ds = gs;
        l.du = gu;
        bound_to_used(samples, &l);
      }
    }
    // Is its own cell one plain surface? Where the lining turns within a cell (beyond an antenna's end)
    // its spread is the turn's. Far ahead a cell may hold too few points to tell: the plane through its
    // neighbours stands for it where each of them is one plain surface (not beside a turn, whose cell
    // tilts the plane).
    if (!known(ci)) {
      if (plane_fitted && all_plain) l.surface_bound_m = l.hi_m;
    } else {
      const Stat& own = cell_stat(ci);
      if (own.sigma_m <= cfg.surface_sigma_m) {
        l.surface_bound_m = own.median_m;
      } else if (static_cast<int>(start[ci + 1] - start[ci]) >= kOwnPlanePoints) {
        // It spreads beyond one plain surface: where the lining turns within it, its own points follow
        // the turn, which the plane through its neighbours' medians cuts across (its near part stood
        // 15 mm and more out of that plane, and far ahead a deep narrowing's edges were reported as
        // raised objects and frames at their noise's near tail, 2 cm too near). Its own plane is the
        // surface there where it describes three quarters of its points at most surface_sigma_m off
        // and passes through the cell's middle as the neighbourhood's model does (the same surface,
        // turning): not where a plate fills most of the cell, whose plane would make it the lining.
        samples.clear();  // the neighbourhood's are done with (and its spreads, the residuals' scratch)
        for (uint32_t k = start[ci]; k < start[ci + 1]; ++k) {
          const auto& p = zone[member[k]];
          samples.push_back({p.s_m, p.u_m, p.clearance_m, true});
        }
        double oc0, ods, odu, own_sigma_m;
        const bool fitted = fit_own_plane(samples, own.s_m, own.u_m, &oc0, &ods, &odu, &own_sigma_m, sigmas);
        const size_t kept = static_cast<size_t>(std::count_if(samples.begin(), samples.end(), [](const Sample& x) { return x.used; }));
        const bool same_surface = std::abs(oc0 - l.at(own.s_m, own.u_m)) <= std::max(3.0 * l.sigma_m, cfg.min_proud_m);
        if (fitted && own_sigma_m <= cfg.surface_sigma_m && 4 * kept >= 3 * samples.size() && same_surface) {
          Lining& o = own_planes.emplace_back(Lining{oc0, ods, odu, own.s_m, own.u_m});
          bound_to_used(samples, &o);
          l.own_plane = static_cast<int32_t>(own_planes.size() - 1);
        }
      }
    }
    return l;
  };

  // 4. The candidates. A grid clearance near the band's edge is replaced by the exact one first. Near a
  // monitor contour (the lining between antennas) only what stands proud counts, up to the lining
  // window: nothing there can intrude, and the lining's distance to it is its own.
  const double band_edge = std::max(band_m, margin);
  auto lining_of = [&](const envelope::ZonePoint& z, size_t ci, double* lining_m, double* sigma_m, bool* absent, double* surface_m, double* surface_model_m) {
    const Lining& l = lining_at(z, ci);
    *lining_m = cfg.nominal_gap_m;
    *sigma_m = cfg.fallback_sigma_m;
    *absent = l.absent;
    *surface_m = INFINITY;
    *surface_model_m = INFINITY;
    if (!l.known) return false;
    double u = z.u_m;
    const double perimeter = cells.perimeter(z.contour);
    if (u - l.u0_m > 0.5 * perimeter) u -= perimeter;
    if (l.u0_m - u > 0.5 * perimeter) u += perimeter;
    *lining_m = l.at(z.s_m, u);
    *sigma_m = l.sigma_m;
    // The surface there (a point within a band seed of surface_model_m stands for surface_m): the
    // model, never beyond its bound (Lining::surface_bound_m), or the cell's own plane where the
    // lining turns within it. Beside a cell where the lining turns, the plane through the 3 x 3
    // medians is tilted by that cell's (6-16 mm beyond a plain cell's lining); on a ramp, the plane at
    // the cell's near end is the nearer of the two.
    *surface_model_m = *lining_m;
    if (l.own_plane >= 0) {
      *surface_m = *surface_model_m = own_planes[static_cast<size_t>(l.own_plane)].at(z.s_m, u);
    } else if (std::isfinite(l.surface_bound_m)) {
      *surface_m = std::min(*lining_m, l.surface_bound_m);
    }
    return true;
  };
  for (size_t i = 0; i < zone.size(); ++i) {
    const auto& z = zone[i];
    if (z.clearance_m >= cfg.lining_window_m) continue;
    const bool monitor = env.is_monitor(z.contour);
    double lining_m, sigma_m, surface_m, surface_model_m;
    bool lining_absent;
    const bool lining_known = lining_of(z, static_cast<size_t>(cell_of[i]), &lining_m, &sigma_m, &lining_absent, &surface_m, &surface_model_m);
    const double seed_proud = std::max(cfg.proud_sigmas * sigma_m, cfg.min_proud_m);
    const double grow_proud = std::min(seed_proud, std::max(cfg.grow_sigmas * sigma_m, cfg.min_grow_m));
    const double edge = monitor ? cfg.lining_window_m : band_edge;
    const double slack = z.exact ? 0.0 : envelope::SweptEnvelope::kGridError_m;
    // Neither inside the inflated envelope nor standing out of the lining enough to support a cluster,
    // whatever the exact distance (the grid's is within slack of it): most points end here, and the
    // exact distance (a quarter of a microsecond) is left for the few that may be candidates.
    const bool maybe_intrusion = !monitor && z.clearance_m - slack < margin;
    if (!maybe_intrusion && lining_m - z.clearance_m < grow_proud - slack) {
      if (z.clearance_m < edge) {
        ++r.band_points;
        if (!lining_known) ++r.fallback_points;
      }
      continue;
    }
    double distance = z.clearance_m;
    if (!z.exact) {
      distance = env.exact({z.y_m, z.z_m}, z.contour).distance_m;
      ++r.refined_points;
    }
    const double proud = lining_m - distance;
    const bool intrusion = !monitor && distance < margin;
    const bool in_band = distance < edge;
    // Evidence adds to what the window's own points seed, never seeds itself, and only where it stands
    // out of the lining as a seed would: 15 s of a lining's noise hold far more of its near tail than
    // 10 frames do. As seeds, the clean 1 km at 12 km/h raised a false alarm (and 5-20 times the false
    // detections where one seed of the window's had to be among them); as support, linking the
    // window's seeds, the clean 1 km at 5 km/h raised one and 36 false detections per km (against 14).
    // A thin object's earlier returns stand well out of it and add to the few it shows now.
    const bool evidence = z.frame_slot == densify::kEvidenceSlot;
    if (evidence && proud < seed_proud) continue;
    bool seed = false;
    if (intrusion) {
      ++r.intrusion_points;
      seed = true;
    } else if (in_band) {
      ++r.band_points;
      if (!lining_known) ++r.fallback_points;
      seed = proud >= seed_proud;
      if (seed) ++r.proud_points;
    }
    seed = seed && !evidence;
    if (!seed && !evidence) {
      if (proud < grow_proud) continue;
      ++r.support_points;
    }
    // What the decision needs: the clearance to the actuators' envelope (a monitor contour is not one).
    const auto real = monitor ? env.working().clearance({z.y_m, z.z_m}) : envelope::Clearance{distance, z.contour};
    const bool lining_noise = intrusion && lining_known && lining_m >= margin && proud < seed_proud;
    const bool lining_surface = intrusion && lining_known && !lining_absent && std::isfinite(surface_m) && surface_model_m - distance < seed_proud;
    const bool lining_inside = intrusion && lining_known && lining_m < margin && proud < seed_proud;
    r.candidates.push_back({static_cast<uint32_t>(i), seed, intrusion, lining_noise, lining_absent, static_cast<int8_t>(real.actuator),
                            static_cast<float>(real.plain_m), static_cast<float>(lining_m), static_cast<float>(proud),
                            static_cast<float>(sigma_m), lining_surface, static_cast<float>(lining_surface ? surface_m : lining_m),
                            lining_inside, !lining_known, evidence});
  }
  return r;
}

}  // namespace tg::cluster
