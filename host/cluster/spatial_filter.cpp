#include "host/cluster/spatial_filter.hpp"

#include <algorithm>
#include <cmath>

#include "common/config.hpp"
#include "host/envelope/contour.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>

namespace tg::cluster {
namespace {

// A cell key and the point's clearance quantised to 0.1 mm share one 64-bit word, so one integer sort
// groups the cells and orders each cell's values (median and MAD without a second pass).
constexpr double kQuantum_m = 1e-4;
constexpr int64_t kValueOffset = 1 << 15;    // clearance -3.2768 .. +3.2767 m
constexpr int kValueBits = 16;
constexpr int kUBits = 12;                   // u bins per contour
constexpr int kSBits = 20;                   // s bins, offset
constexpr int64_t kSOffset = 1 << 19;
// Beyond a convex corner of a contour the lining's distance grows as 1 / cos of the angle around the
// corner, so cells there must be narrow in angle: the corner's fan counts as an arc of this radius in
// the along-contour coordinate (10 cm cells: 11 degrees).
constexpr double kCornerRadius_m = 0.5;

uint64_t cell_of(int dir, int actuator, int64_t s_bin, int64_t u_bin) {
  return (static_cast<uint64_t>(dir > 0) << (kSBits + kUBits + 2)) | (static_cast<uint64_t>(actuator) << (kSBits + kUBits)) |
         (static_cast<uint64_t>(s_bin + kSOffset) << kUBits) | static_cast<uint64_t>(u_bin);
}

uint16_t quantise(double clearance_m) {
  const int64_t q = std::llround(clearance_m / kQuantum_m) + kValueOffset;
  return static_cast<uint16_t>(std::clamp<int64_t>(q, 0, 65535));
}
double value_of(uint64_t word) { return (static_cast<int64_t>(word & 0xffff) - kValueOffset) * kQuantum_m; }

struct Cell {
  uint64_t key;
  int count;
  double median_m;
  double sigma_m;
  double s_m = 0, u_m = 0;  // mean position of its points
};

// The lining near a cell: a plane c = c0 + ds * (s - s0) + du * (u - u0) through its neighbours.
struct Lining {
  double c0_m, ds, du, s0_m, u0_m;
  double sigma_m;
  bool known;
  double at(double s_m, double u_m) const { return c0_m + ds * (s_m - s0_m) + du * (u_m - u0_m); }
};

struct Sample {
  double s, u, c, w;
};

// Least-squares plane through the samples; false when they do not span both directions.
bool fit_plane(const std::vector<Sample>& v, double s0, double u0, double* c0, double* ds, double* du) {
  // Normal equations of c = a + b (s - s0) + d (u - u0).
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d y = Eigen::Vector3d::Zero();
  for (const auto& x : v) {
    if (x.w <= 0) continue;
    const Eigen::Vector3d r(1, x.s - s0, x.u - u0);
    A += x.w * r * r.transpose();
    y += x.w * x.c * r;
  }
  if (A(0, 0) < 3) return false;
  Eigen::LDLT<Eigen::Matrix3d> ldlt(A);
  if (ldlt.info() != Eigen::Success || std::abs(A.determinant()) < 1e-12 * A(0, 0) * A(0, 0) * A(0, 0)) return false;
  const Eigen::Vector3d sol = ldlt.solve(y);
  *c0 = sol[0];
  *ds = sol[1];
  *du = sol[2];
  return sol.allFinite();
}

}  // namespace

FilterConfig parse_filter_config(config::Node& n) {
  FilterConfig c;
  c.lining_window_m = n.number("lining_window_m", {0.02, 2, "m"}, c.lining_window_m);
  c.cell_along_m = n.number("cell_along_m", {0.05, 5, "m"}, c.cell_along_m);
  c.cell_across_m = n.number("cell_across_m", {0.01, 1, "m"}, c.cell_across_m);
  c.nominal_gap_m = n.number("nominal_gap_m", {0.0, 1, "m"}, c.nominal_gap_m);
  c.fallback_sigma_m = n.number("fallback_sigma_m", {0.0, 0.2, "m"}, c.fallback_sigma_m);
  c.min_cell_points = static_cast<int>(n.integer("min_cell_points", {1, 10000}, c.min_cell_points));
  c.proud_sigmas = n.number("proud_sigmas", {0, 20}, c.proud_sigmas);
  c.min_proud_m = n.number("min_proud_m", {0, 0.5, "m"}, c.min_proud_m);
  n.finish();
  return c;
}

FilterResult spatial_filter(std::span<const envelope::ZonePoint> zone, const envelope::SweptEnvelope& env, double band_m,
                            const FilterConfig& cfg) {
  FilterResult r;
  const double margin = env.margin_m();
  std::vector<envelope::ContourFrame> frames;
  std::vector<int64_t> u_bins;
  for (const auto& c : env.working().posed()) {
    frames.emplace_back(c, kCornerRadius_m);
    u_bins.push_back(std::max<int64_t>(1, std::min<int64_t>((1 << kUBits) - 1,
                                                            std::llround(frames.back().perimeter_m() / cfg.cell_across_m))));
  }

  // 1. Every zone point near enough the envelope is a sample of whatever surface is there.
  std::vector<uint64_t> keyed;
  keyed.reserve(zone.size());
  std::vector<uint64_t> cell_of_point(zone.size(), ~0ull);
  std::vector<float> u_of_point(zone.size(), 0.0f);
  for (size_t i = 0; i < zone.size(); ++i) {
    const auto& z = zone[i];
    if (z.clearance_m > cfg.lining_window_m) continue;
    const auto a = static_cast<size_t>(z.actuator);
    const auto fc = frames[a].at({z.y_m, z.z_m});
    const int64_t u_bin = std::min<int64_t>(u_bins[a] - 1, static_cast<int64_t>(fc.u_m / frames[a].perimeter_m() * u_bins[a]));
    const int64_t s_bin = std::clamp<int64_t>(static_cast<int64_t>(std::floor(z.s_m / cfg.cell_along_m)), -kSOffset + 1, kSOffset - 2);
    const uint64_t cell = cell_of(z.direction, z.actuator, s_bin, u_bin);
    cell_of_point[i] = cell;
    u_of_point[i] = static_cast<float>(fc.u_m);
    keyed.push_back((cell << kValueBits) | quantise(z.clearance_m));
  }
  std::sort(keyed.begin(), keyed.end());

  // 2. Per cell: median and MAD of the clearances.
  std::vector<Cell> cells;
  std::vector<double> dev;
  for (size_t b = 0; b < keyed.size();) {
    const uint64_t key = keyed[b] >> kValueBits;
    size_t e = b;
    while (e < keyed.size() && (keyed[e] >> kValueBits) == key) ++e;
    const size_t n = e - b;
    const double med = 0.5 * (value_of(keyed[b + (n - 1) / 2]) + value_of(keyed[b + n / 2]));
    dev.clear();
    for (size_t k = b; k < e; ++k) dev.push_back(std::abs(value_of(keyed[k]) - med));
    std::nth_element(dev.begin(), dev.begin() + static_cast<long>(n / 2), dev.end());
    cells.push_back({key, static_cast<int>(n), med, 1.4826 * dev[n / 2]});
    if (static_cast<int>(n) >= cfg.min_cell_points) ++r.lining_cells;
    b = e;
  }

  auto index_of = [&](uint64_t key) -> size_t {
    auto it = std::lower_bound(cells.begin(), cells.end(), key, [](const Cell& c, uint64_t k) { return c.key < k; });
    return it != cells.end() && it->key == key ? static_cast<size_t>(it - cells.begin()) : cells.size();
  };
  auto find = [&](uint64_t key) -> const Cell* {
    const size_t i = index_of(key);
    return i < cells.size() ? &cells[i] : nullptr;
  };
  // Mean position of each cell's points (the abscissa of its median). u is unwrapped per cell later.
  for (size_t i = 0; i < zone.size(); ++i) {
    if (cell_of_point[i] == ~0ull) continue;
    Cell& c = cells[index_of(cell_of_point[i])];
    c.s_m += zone[i].s_m / c.count;
    c.u_m += u_of_point[i] / c.count;
  }

  // 3. The lining of a cell: a plane through the medians of its 3 x 3 neighbourhood (the lining's
  // distance to the contour changes across a cell near the contour's corners), fitted again without
  // the cells that stand out of it (an object filling a cell); the median where a plane is not
  // defined.
  std::vector<Lining> lining(cells.size());
  std::vector<double> meds, sigmas;
  std::vector<Sample> samples;
  for (size_t ci = 0; ci < cells.size(); ++ci) {
    const uint64_t key = cells[ci].key;
    const int dir = ((key >> (kSBits + kUBits + 2)) & 1) ? 1 : -1;
    const int act = static_cast<int>((key >> (kSBits + kUBits)) & 3);
    const int64_t s_bin = static_cast<int64_t>((key >> kUBits) & ((1ull << kSBits) - 1)) - kSOffset;
    const int64_t u_bin = static_cast<int64_t>(key & ((1ull << kUBits) - 1));
    const int64_t nu = u_bins[static_cast<size_t>(act)];
    const double perimeter = frames[static_cast<size_t>(act)].perimeter_m();
    const double s0 = (static_cast<double>(s_bin) + 0.5) * cfg.cell_along_m;
    const double u0 = (static_cast<double>(u_bin) + 0.5) * perimeter / static_cast<double>(nu);
    meds.clear();
    sigmas.clear();
    samples.clear();
    for (int64_t ds = -1; ds <= 1; ++ds) {
      for (int64_t du = -1; du <= 1; ++du) {
        const Cell* c = find(cell_of(dir, act, s_bin + ds, ((u_bin + du) % nu + nu) % nu));
        if (!c || c->count < cfg.min_cell_points) continue;
        meds.push_back(c->median_m);
        sigmas.push_back(c->sigma_m);
        double u = c->u_m;  // unwrap across u = 0
        if (u - u0 > 0.5 * perimeter) u -= perimeter;
        if (u0 - u > 0.5 * perimeter) u += perimeter;
        samples.push_back({c->s_m, u, c->median_m, 1.0});
      }
    }
    if (meds.empty()) {
      lining[ci] = {cfg.nominal_gap_m, 0, 0, s0, u0, cfg.fallback_sigma_m, false};
      continue;
    }
    std::nth_element(meds.begin(), meds.begin() + static_cast<long>(meds.size() / 2), meds.end());
    std::nth_element(sigmas.begin(), sigmas.begin() + static_cast<long>(sigmas.size() / 2), sigmas.end());
    const double sigma = sigmas[sigmas.size() / 2];
    Lining l{meds[meds.size() / 2], 0, 0, s0, u0, sigma, true};
    double c0, gs, gu;
    if (samples.size() >= 4 && fit_plane(samples, s0, u0, &c0, &gs, &gu)) {
      // Drop cells far off the plane (objects), refit once.
      const double tol = std::max(3.0 * sigma, cfg.min_proud_m);
      int dropped = 0;
      for (auto& x : samples) {
        if (std::abs(x.c - (c0 + gs * (x.s - s0) + gu * (x.u - u0))) > tol) {
          x.w = 0;
          ++dropped;
        }
      }
      if (dropped == 0 || fit_plane(samples, s0, u0, &c0, &gs, &gu)) l = {c0, gs, gu, s0, u0, sigma, true};
    }
    lining[ci] = l;
  }

  // 4. The candidates.
  for (size_t i = 0; i < zone.size(); ++i) {
    const auto& z = zone[i];
    if (z.clearance_m >= band_m && z.clearance_m >= margin) continue;
    double lining_m = cfg.nominal_gap_m, sigma_m = cfg.fallback_sigma_m;
    bool known = false;
    if (cell_of_point[i] != ~0ull) {
      const Lining& l = lining[index_of(cell_of_point[i])];
      double u = u_of_point[i];
      const double perimeter = frames[static_cast<size_t>(z.actuator)].perimeter_m();
      if (u - l.u0_m > 0.5 * perimeter) u -= perimeter;
      if (l.u0_m - u > 0.5 * perimeter) u += perimeter;
      lining_m = l.at(z.s_m, u);
      sigma_m = l.sigma_m;
      known = l.known;
    }
    const double proud = lining_m - z.clearance_m;
    const bool intrusion = z.clearance_m < margin;
    if (!intrusion) {
      ++r.band_points;
      if (!known) ++r.fallback_points;
      if (proud < std::max(cfg.proud_sigmas * sigma_m, cfg.min_proud_m)) continue;
      ++r.proud_points;
    } else {
      ++r.intrusion_points;
    }
    r.candidates.push_back({static_cast<uint32_t>(i), intrusion, static_cast<float>(lining_m), static_cast<float>(proud),
                            static_cast<float>(sigma_m)});
  }
  return r;
}

}  // namespace tg::cluster
