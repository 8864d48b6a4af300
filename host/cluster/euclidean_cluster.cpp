#include "host/cluster/euclidean_cluster.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

#include "common/config.hpp"
#include "common/parallel.hpp"

namespace tg::cluster {
namespace {

constexpr int64_t kBias = 1 << 20;  // cell coordinates +- 1M cells (+- 25 km at 25 mm)

uint64_t pack(int64_t x, int64_t y, int64_t z) {
  return (static_cast<uint64_t>(x + kBias) << 42) | (static_cast<uint64_t>(y + kBias) << 21) | static_cast<uint64_t>(z + kBias);
}

class UnionFind {
 public:
  explicit UnionFind(size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0u); }
  uint32_t find(uint32_t a) {
    while (parent_[a] != a) {
      parent_[a] = parent_[parent_[a]];  // path halving
      a = parent_[a];
    }
    return a;
  }
  void join(uint32_t a, uint32_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }

 private:
  std::vector<uint32_t> parent_;
};

}  // namespace

ClusterConfig parse_cluster_config(config::Node& n) {
  ClusterConfig c;
  c.tolerance_m = n.number("tolerance_m", {0.001, 1, "m"}, c.tolerance_m);
  c.along_tolerance_m = n.number("along_tolerance_m", {0.001, 2, "m"}, c.along_tolerance_m);
  c.min_points = static_cast<int>(n.integer("min_points", {1, 100000}, c.min_points));
  c.max_points = static_cast<int>(n.integer("max_points", {1, 100000000}, c.max_points));
  c.min_seeds = static_cast<int>(n.integer("min_seeds", {0, 100000}, c.min_seeds));
  c.evidence_seeds = static_cast<int>(n.integer("evidence_seeds", {0, 100000}, c.evidence_seeds));
  c.evidence_proud_sigmas = n.number("evidence_proud_sigmas", {0, 20}, c.evidence_proud_sigmas);
  c.evidence_within_m = n.number("evidence_within_m", {0, 100, "m"}, c.evidence_within_m);
  c.range_scale_from_m = n.number("range_scale_from_m", {0.1, 100, "m"}, c.range_scale_from_m);
  c.max_range_scale = n.number("max_range_scale", {1, 10}, c.max_range_scale);
  c.fragment_gap_m = n.number("fragment_gap_m", {0, 0.5, "m"}, c.fragment_gap_m);
  c.fragment_max_m = n.number("fragment_max_m", {0, 5, "m"}, c.fragment_max_m);
  if (c.max_points < c.min_points) {
    throw config::Error(n.key_path("max_points"), std::to_string(c.max_points), "max_points >= min_points");
  }
  n.finish();
  return c;
}

float range_scale(const ClusterConfig& cfg, double ahead_m) {
  return static_cast<float>(std::clamp(ahead_m / cfg.range_scale_from_m, 1.0, std::max(1.0, cfg.max_range_scale)));
}

Clusters euclidean_clusters(std::span<const Eigen::Vector3f> pts, const ClusterConfig& cfg, std::span<const uint8_t> seeds,
                            std::span<const float> scales, int threads) {
  Clusters out;
  const size_t n = pts.size();
  out.label.assign(n, -1);
  if (n == 0) return out;
  // Scale along the track so that the metric is isotropic with the cross-track tolerance.
  const float sx = static_cast<float>(cfg.tolerance_m / cfg.along_tolerance_m);
  const bool scaled = !scales.empty();
  const float r = static_cast<float>(cfg.tolerance_m), r2 = r * r;
  std::vector<Eigen::Vector3f> q(n);
  for (size_t i = 0; i < n; ++i) q[i] = {pts[i].x() * sx, pts[i].y(), pts[i].z()};

  UnionFind uf(n);
  // Links every pair of the points idx nearer than their tolerance, in a grid of cells of the given
  // size (at least the largest tolerance among them). A change of cross-section puts tens of
  // thousands of lining points into the zone, dozens to a cell: the points are copied in cell order
  // (the scattered reads were the cost), and a pair of cells already joined into one cluster is not
  // looked at again; the clusters, the connected components of the links, are the same.
  // A grid's buffers, and the joins it found: (point, point of the same cluster), global indices.
  struct Grid {
    std::vector<std::pair<uint64_t, uint32_t>> keyed;
    std::vector<uint64_t> cell_key;
    std::vector<uint32_t> cell_start;
    std::vector<Eigen::Vector3f> cq;  // points in cell order
    std::vector<float> cs;            // their scales
    std::vector<uint8_t> cell_whole;  // the cell's points all in one cluster (stays so: clusters only join)
    std::vector<std::pair<uint32_t, uint32_t>> joins;
  };
  auto link_grid = [&](const std::vector<uint32_t>& idx, float cell, Grid& g) {
    auto& [keyed, cell_key, cell_start, cq, cs, cell_whole, joins] = g;
    const float inv = 1.0f / cell;
    keyed.resize(idx.size());
    for (size_t k = 0; k < idx.size(); ++k) {
      const Eigen::Vector3f& p = q[idx[k]];
      keyed[k] = {pack(static_cast<int64_t>(std::floor(p.x() * inv)), static_cast<int64_t>(std::floor(p.y() * inv)),
                       static_cast<int64_t>(std::floor(p.z() * inv))),
                  idx[k]};
    }
    std::sort(keyed.begin(), keyed.end());
    cq.resize(keyed.size());
    cs.resize(scaled ? keyed.size() : 0);
    for (size_t k = 0; k < keyed.size(); ++k) {
      cq[k] = q[keyed[k].second];
      if (scaled) cs[k] = scales[keyed[k].second];
    }
    // Occupied cells: [start, end) ranges of keyed.
    cell_key.clear();
    cell_start.clear();
    for (size_t i = 0; i < keyed.size(); ++i) {
      if (i == 0 || keyed[i].first != keyed[i - 1].first) {
        cell_key.push_back(keyed[i].first);
        cell_start.push_back(static_cast<uint32_t>(i));
      }
    }
    cell_start.push_back(static_cast<uint32_t>(keyed.size()));
    cell_whole.assign(cell_key.size(), 0);
    UnionFind local(keyed.size());  // over cell order
    auto near = [&](uint32_t a, uint32_t b) {
      const float d2 = (cq[b] - cq[a]).squaredNorm();
      if (!scaled) return d2 <= r2;
      const float k = 0.5f * (cs[a] + cs[b]);
      return d2 <= r2 * k * k;
    };
    auto whole = [&](size_t c) {
      if (cell_whole[c]) return true;
      const uint32_t root = local.find(cell_start[c]);
      for (uint32_t a = cell_start[c] + 1; a < cell_start[c + 1]; ++a)
        if (local.find(a) != root) return false;
      cell_whole[c] = 1;
      return true;
    };
    auto link_cells = [&](size_t c, size_t o) {
      const uint32_t a0 = cell_start[c], a1 = cell_start[c + 1], b0 = cell_start[o], b1 = cell_start[o + 1];
      const bool wa = whole(c), wb = whole(o);
      if (wa && wb) {
        if (local.find(a0) == local.find(b0)) return;
        // One link joins the two.
        for (uint32_t a = a0; a < a1; ++a)
          for (uint32_t b = b0; b < b1; ++b)
            if (near(a, b)) return local.join(a, b);
        return;
      }
      // Against a cell whose points are one cluster, each point of the other needs one link into it,
      // none once it is in it.
      auto into_whole = [&](uint32_t x0, uint32_t x1, uint32_t y0, uint32_t y1) {
        for (uint32_t x = x0; x < x1; ++x) {
          if (local.find(x) == local.find(y0)) continue;
          for (uint32_t y = y0; y < y1; ++y)
            if (near(x, y)) {
              local.join(x, y);
              break;
            }
        }
      };
      if (wb) return into_whole(a0, a1, b0, b1);
      if (wa) return into_whole(b0, b1, a0, a1);
      for (uint32_t a = a0; a < a1; ++a)
        for (uint32_t b = b0; b < b1; ++b)
          if (near(a, b)) local.join(a, b);
    };
    // Each unordered pair of neighbouring cells once: the cell itself and its 13 "later" neighbours.
    static constexpr int kForward[13][3] = {{0, 0, 1},  {0, 1, -1}, {0, 1, 0},  {0, 1, 1},  {1, -1, -1},
                                            {1, -1, 0}, {1, -1, 1}, {1, 0, -1}, {1, 0, 0},  {1, 0, 1},
                                            {1, 1, -1}, {1, 1, 0},  {1, 1, 1}};
    const int64_t step[3] = {int64_t{1} << 42, int64_t{1} << 21, 1};
    // Each forward neighbour's key is the cell's key plus a positive constant, so it grows with the
    // cell's: one cursor per direction walks the sorted keys once (a binary search per cell and
    // direction was a third of the clustering at a change of cross-section, 20,000 cells).
    const size_t cells = cell_key.size();
    std::array<size_t, 13> cursor{};
    for (size_t c = 0; c < cells; ++c) {
      for (uint32_t a = cell_start[c]; a < cell_start[c + 1]; ++a)
        for (uint32_t b = a + 1; b < cell_start[c + 1]; ++b)
          if (near(a, b)) local.join(a, b);
      for (size_t k = 0; k < 13; ++k) {
        const auto& d = kForward[k];
        const uint64_t nk = static_cast<uint64_t>(static_cast<int64_t>(cell_key[c]) + d[0] * step[0] + d[1] * step[1] + d[2] * step[2]);
        size_t& at = cursor[k];
        while (at < cells && cell_key[at] < nk) ++at;
        if (at < cells && cell_key[at] == nk) link_cells(c, at);
      }
    }
    joins.clear();
    for (uint32_t k = 0; k < keyed.size(); ++k) {
      const uint32_t root = local.find(k);
      if (root != k) joins.emplace_back(keyed[k].second, keyed[root].second);
    }
  };

  // The point sets to link, each with its cell size (the largest tolerance among its points).
  std::vector<std::vector<uint32_t>> sets;
  std::vector<float> set_reach;
  if (!scaled) {
    sets.emplace_back(n);
    std::iota(sets[0].begin(), sets[0].end(), 0u);
    set_reach.push_back(r);
  } else {
    // Far ahead the tolerances grow (scales up to 2.5), and one grid sized for the largest made the
    // near points, the densest, compare with 15 times the neighbours they can have: a change of
    // cross-section (70,000 candidates) took 110-130 ms. Bands of scale instead, each in a grid sized
    // for its own largest tolerance, with the points of lower bands that one of its points may reach
    // (within that tolerance along the track, the first coordinate): every pair is looked at in the
    // band of its larger scale, against its own tolerance, so the links are the same.
    constexpr float kBand = 0.25f;
    std::vector<int> band(n);
    int bands = 0;
    for (size_t i = 0; i < n; ++i) {
      band[i] = std::max(0, static_cast<int>(std::floor((scales[i] - 1.0f) / kBand)));
      bands = std::max(bands, band[i] + 1);
    }
    sets.resize(static_cast<size_t>(bands));
    set_reach.assign(static_cast<size_t>(bands), 0.0f);
    parallel_for(static_cast<size_t>(bands), threads, [&](size_t jb, int) {
      const int j = static_cast<int>(jb);
      std::vector<uint32_t>& with_lower = sets[jb];
      float kmax = 0;
      for (size_t i = 0; i < n; ++i) {
        if (band[i] != j) continue;
        with_lower.push_back(static_cast<uint32_t>(i));
        kmax = std::max(kmax, scales[i]);
      }
      if (with_lower.empty()) return;
      const float reach = r * kmax;
      set_reach[jb] = reach;
      if (j == 0) return;  // no lower band (and the nearest band is the largest: 60,000 points to sort for nothing)
      std::vector<float> band_x;
      for (uint32_t i : with_lower) band_x.push_back(q[i].x());
      std::sort(band_x.begin(), band_x.end());
      for (size_t i = 0; i < n; ++i) {
        if (band[i] >= j) continue;
        const float x = q[i].x();
        const auto it = std::lower_bound(band_x.begin(), band_x.end(), x - reach);
        if (it != band_x.end() && *it <= x + reach) with_lower.push_back(static_cast<uint32_t>(i));
      }
    });
  }
  // Linked on `threads` workers, a large set in slabs along the track: a slab takes the points from
  // one reach before its start, so every pair near enough to link lies whole in the slab of its
  // further point. The joins are made afterwards; the clusters do not depend on their order.
  constexpr size_t kSlabFrom = 8000;
  struct Item {
    std::vector<uint32_t> points;
    float reach;
  };
  std::vector<Item> items;
  for (size_t k = 0; k < sets.size(); ++k) {
    auto& set = sets[k];
    if (set.empty()) continue;
    const size_t slabs = threads > 1 && set.size() >= kSlabFrom ? static_cast<size_t>(threads) : 1;
    if (slabs == 1) {
      items.push_back({std::move(set), set_reach[k]});
      continue;
    }
    std::vector<float> xs;
    xs.reserve(set.size());
    for (uint32_t i : set) xs.push_back(q[i].x());
    std::vector<float> start(slabs, -INFINITY);
    for (size_t t = 1; t < slabs; ++t) {
      auto at = xs.begin() + static_cast<long>(t * xs.size() / slabs);
      std::nth_element(xs.begin(), at, xs.end());
      start[t] = *at;
    }
    std::sort(start.begin(), start.end());
    const size_t first = items.size();
    items.resize(first + slabs);
    for (uint32_t i : set) {
      const float x = q[i].x();
      for (size_t t = 0; t < slabs; ++t) {
        const bool before_end = t + 1 == slabs || x < start[t + 1];
        // (a reach and a little: the pairs' own test rounds in float)
        if (x >= start[t] - 1.001f * set_reach[k] && before_end) items[first + t].points.push_back(i);
      }
    }
    for (size_t t = 0; t < slabs; ++t) items[first + t].reach = set_reach[k];
  }
  std::vector<Grid> grids(items.size());
  parallel_for(items.size(), threads, [&](size_t k, int) { link_grid(items[k].points, items[k].reach, grids[k]); });
  for (const auto& g : grids)
    for (const auto& [a, b] : g.joins) uf.join(a, b);

  // Roots -> clusters, largest first; too small or too large are dropped.
  std::vector<uint32_t> size(n, 0), seeded(n, 0);
  for (size_t i = 0; i < n; ++i) {
    const uint32_t root = uf.find(static_cast<uint32_t>(i));
    ++size[root];
    seeded[root] += seeds.empty() ? 1u : (seeds[i] != 0);
  }
  const int min_seeds = seeds.empty() ? 0 : cfg.min_seeds;
  std::vector<uint32_t> roots;
  for (size_t i = 0; i < n; ++i) {
    if (uf.find(static_cast<uint32_t>(i)) == i && static_cast<int>(size[i]) >= cfg.min_points &&
        static_cast<int>(size[i]) <= cfg.max_points && static_cast<int>(seeded[i]) >= min_seeds) {
      roots.push_back(static_cast<uint32_t>(i));
    }
  }
  std::stable_sort(roots.begin(), roots.end(), [&](uint32_t a, uint32_t b) { return size[a] > size[b]; });
  std::vector<int32_t> index_of_root(n, -1);
  out.members.resize(roots.size());
  for (size_t k = 0; k < roots.size(); ++k) {
    index_of_root[roots[k]] = static_cast<int32_t>(k);
    out.members[k].reserve(size[roots[k]]);
  }
  for (size_t i = 0; i < n; ++i) {
    const int32_t k = index_of_root[uf.find(static_cast<uint32_t>(i))];
    out.label[i] = k;
    if (k >= 0) out.members[static_cast<size_t>(k)].push_back(static_cast<uint32_t>(i));
  }
  return out;
}

void merge_fragments(Clusters& clusters, std::span<const Eigen::Vector3f> points, const ClusterConfig& config) {
  if (config.fragment_gap_m <= 0 || clusters.members.size() < 2) return;
  struct Box {
    Eigen::Vector3f lo, hi;
  };
  std::vector<Box> box;
  for (const auto& m : clusters.members) {
    Box b{points[m.front()], points[m.front()]};
    for (uint32_t i : m) {
      b.lo = b.lo.cwiseMin(points[i]);
      b.hi = b.hi.cwiseMax(points[i]);
    }
    box.push_back(b);
  }
  const Eigen::Vector3f gap_allowed(static_cast<float>(config.along_tolerance_m), static_cast<float>(config.fragment_gap_m),
                                    static_cast<float>(config.fragment_gap_m));
  const float max_extent = static_cast<float>(config.fragment_max_m);
  // Greedy: join a pair whenever it qualifies, until none does (a handful of clusters per cycle).
  for (bool joined = true; joined;) {
    joined = false;
    for (size_t a = 0; a < clusters.members.size(); ++a) {
      for (size_t b = a + 1; b < clusters.members.size(); ++b) {
        const Eigen::Vector3f gap = (box[b].lo - box[a].hi).cwiseMax(box[a].lo - box[b].hi).cwiseMax(0.0f);
        if ((gap.array() > gap_allowed.array()).any()) continue;
        const Box u{box[a].lo.cwiseMin(box[b].lo), box[a].hi.cwiseMax(box[b].hi)};
        if ((u.hi - u.lo).maxCoeff() > max_extent) continue;
        auto& into = clusters.members[a];
        into.insert(into.end(), clusters.members[b].begin(), clusters.members[b].end());
        box[a] = u;
        clusters.members.erase(clusters.members.begin() + static_cast<long>(b));
        box.erase(box.begin() + static_cast<long>(b));
        joined = true;
        --b;
      }
    }
  }
  std::stable_sort(clusters.members.begin(), clusters.members.end(), [](const auto& x, const auto& y) { return x.size() > y.size(); });
  for (size_t k = 0; k < clusters.members.size(); ++k) {
    std::sort(clusters.members[k].begin(), clusters.members[k].end());
    for (uint32_t i : clusters.members[k]) clusters.label[i] = static_cast<int32_t>(k);
  }
}

std::vector<int32_t> nearest_clusters(const Clusters& clusters, std::span<const Eigen::Vector3f> points, std::span<const float> scales,
                                      std::span<const uint32_t> joining, const ClusterConfig& cfg) {
  std::vector<int32_t> nearest(joining.size(), -1);
  if (joining.empty() || clusters.members.empty()) return nearest;
  // The metric of euclidean_clusters: along the track scaled to the tolerance across; cells as large
  // as the longest link (the largest range scale), so a link's ends lie in neighbouring cells.
  const float sx = static_cast<float>(cfg.tolerance_m / cfg.along_tolerance_m);
  const float r = static_cast<float>(cfg.tolerance_m);
  const float inv = 1.0f / (r * static_cast<float>(std::max(1.0, cfg.max_range_scale)));
  auto scaled = [&](uint32_t i) { return Eigen::Vector3f(points[i].x() * sx, points[i].y(), points[i].z()); };
  auto cell_of = [&](const Eigen::Vector3f& q) {
    return std::array<int64_t, 3>{static_cast<int64_t>(std::floor(q.x() * inv)), static_cast<int64_t>(std::floor(q.y() * inv)),
                                  static_cast<int64_t>(std::floor(q.z() * inv))};
  };
  std::vector<std::pair<uint64_t, uint32_t>> keyed;  // (cell, clustered point), sorted by cell
  for (const auto& members : clusters.members) {
    for (uint32_t i : members) {
      const auto c = cell_of(scaled(i));
      keyed.emplace_back(pack(c[0], c[1], c[2]), i);
    }
  }
  std::sort(keyed.begin(), keyed.end());
  for (size_t j = 0; j < joining.size(); ++j) {
    const uint32_t e = joining[j];
    const Eigen::Vector3f q = scaled(e);
    const auto c = cell_of(q);
    float best = INFINITY;
    int32_t best_cluster = -1;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const uint64_t key = pack(c[0] + dx, c[1] + dy, c[2] + dz);
          auto it = std::lower_bound(keyed.begin(), keyed.end(), std::make_pair(key, 0u));
          for (; it != keyed.end() && it->first == key; ++it) {
            const float reach = r * 0.5f * (scales[it->second] + scales[e]);
            const float d2 = (scaled(it->second) - q).squaredNorm();
            if (d2 <= reach * reach && d2 < best) {
              best = d2;
              best_cluster = clusters.label[it->second];
            }
          }
        }
    nearest[j] = best_cluster;
  }
  return nearest;
}

void attach_to_clusters(Clusters& clusters, std::span<const Eigen::Vector3f> points, std::span<const float> scales,
                        std::span<const uint32_t> joining, const ClusterConfig& cfg) {
  const std::vector<int32_t> nearest = nearest_clusters(clusters, points, scales, joining, cfg);
  for (size_t j = 0; j < joining.size(); ++j) {
    if (nearest[j] < 0) continue;
    clusters.members[static_cast<size_t>(nearest[j])].push_back(joining[j]);
    clusters.label[joining[j]] = nearest[j];
  }
}

void keep_clusters(Clusters& clusters, const std::vector<bool>& keep) {
  size_t kept = 0;
  for (size_t k = 0; k < clusters.members.size(); ++k) {
    if (!keep[k]) {
      for (uint32_t i : clusters.members[k]) clusters.label[i] = -1;
      continue;
    }
    for (uint32_t i : clusters.members[k]) clusters.label[i] = static_cast<int32_t>(kept);
    if (kept != k) clusters.members[kept] = std::move(clusters.members[k]);
    ++kept;
  }
  clusters.members.resize(kept);
}

}  // namespace tg::cluster
