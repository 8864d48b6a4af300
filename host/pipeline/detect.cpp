#include "host/pipeline/detect.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

namespace tg::pipeline {

double watch_distance_m(const envelope::EnvelopeConfig& envelope, const DetectionConfig& config) {
  return std::max({envelope.monitor_band_m, envelope.margin_m, config.filter.lining_window_m});
}

namespace {

// The clusters of the window's candidates (ws.cluster_points, seeds and scales hold every candidate's;
// evidence is attach_evidence's): those of a lining inside the margin (Candidate::lining_inside) and
// the rest each among themselves where apart, all together otherwise; members are candidate indices,
// largest cluster first, as euclidean_clusters gives them.
cluster::Clusters window_clusters(const std::vector<cluster::Candidate>& candidates, bool apart, const DetectionConfig& cfg,
                                  DetectionWorkspace& ws) {
  cluster::Clusters clusters;
  for (const bool inside : {false, true}) {
    if (inside && !apart) break;
    ws.group.clear();
    ws.group_points.clear();
    ws.group_seeds.clear();
    ws.group_scales.clear();
    for (uint32_t k = 0; k < candidates.size(); ++k) {
      if (candidates[k].evidence || (apart && candidates[k].lining_inside != inside)) continue;
      ws.group.push_back(k);
      ws.group_points.push_back(ws.cluster_points[k]);
      ws.group_seeds.push_back(ws.seeds[k]);
      ws.group_scales.push_back(ws.scales[k]);
    }
    cluster::Clusters part = cluster::euclidean_clusters(ws.group_points, cfg.cluster, ws.group_seeds, ws.group_scales, cfg.threads);
    for (auto& members : part.members) {
      for (uint32_t& m : members) m = ws.group[m];
      clusters.members.push_back(std::move(members));
    }
  }
  std::stable_sort(clusters.members.begin(), clusters.members.end(), [](const auto& x, const auto& y) { return x.size() > y.size(); });
  clusters.label.assign(candidates.size(), -1);
  for (size_t k = 0; k < clusters.members.size(); ++k) {
    for (uint32_t m : clusters.members[k]) clusters.label[m] = static_cast<int32_t>(k);
  }
  return clusters;
}

// Each evidence candidate joins the cluster of the nearest of the window's clustered candidates within
// the clustering's link (the same metric: along the track scaled to the tolerance across, times the
// two points' mean range scale); it links nothing itself, so evidence never joins two of the window's
// clusters, nor makes one of candidates that were too few.
void attach_evidence(const std::vector<cluster::Candidate>& candidates, const cluster::ClusterConfig& cfg, DetectionWorkspace& ws,
                     cluster::Clusters& clusters) {
  if (std::none_of(candidates.begin(), candidates.end(), [](const cluster::Candidate& c) { return c.evidence; })) return;
  const float sx = static_cast<float>(cfg.tolerance_m / cfg.along_tolerance_m);
  const float cell = static_cast<float>(cfg.tolerance_m * std::max(1.0, cfg.max_range_scale));
  auto scaled = [&](uint32_t k) { return Eigen::Vector3f(ws.cluster_points[k].x() * sx, ws.cluster_points[k].y(), ws.cluster_points[k].z()); };
  auto key = [&](const Eigen::Vector3f& q, int dx, int dy, int dz) {
    const auto c = [&](float v, int d) { return static_cast<int64_t>(std::floor(v / cell)) + d; };
    return (c(q.x(), dx) * 73856093) ^ (c(q.y(), dy) * 19349663) ^ (c(q.z(), dz) * 83492791);
  };
  std::unordered_multimap<int64_t, uint32_t> grid;
  for (const auto& members : clusters.members)
    for (uint32_t m : members) grid.emplace(key(scaled(m), 0, 0, 0), m);
  std::vector<std::pair<uint32_t, uint32_t>> joins;  // (cluster, evidence candidate)
  for (uint32_t e = 0; e < candidates.size(); ++e) {
    if (!candidates[e].evidence) continue;
    const Eigen::Vector3f q = scaled(e);
    float best = INFINITY;
    int32_t best_cluster = -1;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto [lo, hi] = grid.equal_range(key(q, dx, dy, dz));
          for (auto it = lo; it != hi; ++it) {
            const uint32_t m = it->second;
            const float reach = static_cast<float>(cfg.tolerance_m) * 0.5f * (ws.scales[m] + ws.scales[e]);
            const float d2 = (scaled(m) - q).squaredNorm();
            if (d2 <= reach * reach && d2 < best) {
              best = d2;
              best_cluster = clusters.label[m];
            }
          }
        }
    if (best_cluster >= 0) joins.emplace_back(static_cast<uint32_t>(best_cluster), e);
  }
  for (const auto& [c, e] : joins) {
    clusters.members[c].push_back(e);
    clusters.label[e] = static_cast<int32_t>(c);
  }
}

}  // namespace

Detection detect_obstacles(std::span<const densify::DensePoint> map, const envelope::SweptEnvelope& env,
                           const envelope::PathPrediction& path, double chainage_m, const DetectionConfig& cfg,
                           DetectionWorkspace& ws) {
  Detection d;
  const double band_m = env.config().monitor_band_m;
  const double watch_m = watch_distance_m(env.config(), cfg);

  // 1. Envelope: the points of the zone ahead near the swept envelope, with their clearances.
  ws.zone.clear();
  ws.corridor.clear();
  // Exact distances are left to the filter, for the few points that may be candidates.
  d.sweep = env.sweep(map, path, watch_m, 0.0, ws.zone, &ws.corridor, cfg.threads);
  if (d.sweep.non_finite > 0) {
    // A map with NaNs comes from a broken stage upstream: no guess, the caller commands the fail-safe.
    d.problem = "dense map has " + std::to_string(d.sweep.non_finite) + " non-finite point(s)";
    return d;
  }
  // Nothing near the envelope ahead while the train moves is not an empty path: nobody looked. At a
  // standstill nothing approaches (both ends are swept, and either may show nothing).
  if (path.direction != 0 && d.sweep.watched < cfg.min_view_points) {
    const char* end = path.direction > 0 ? "A" : "B";
    d.problem = "no view ahead of end " + std::string(end) + ": " + std::to_string(d.sweep.watched) +
                " dense-map points near the envelope ahead of it while moving (at least " + std::to_string(cfg.min_view_points) +
                " expected, safety.min_view_points): are heads with end " + end + " configured, running and unobstructed?";
    return d;
  }
  // 2. Spatial filter: inside the inflated envelope, or standing proud of the lining in the band
  // (seeds); standing out of the lining less clearly (support: an object's lower part).
  d.filter = cluster::spatial_filter(ws.zone, env, band_m, cfg.filter);
  // 3. Clustering, in track coordinates (along the path, across it); a cluster needs seeds. A lining
  // that itself lies inside the margin is linked only with itself (Candidate::lining_inside): every
  // point of it there is a candidate, and an object standing on it was one cluster with the whole
  // patch, whose clearance is the lining's, and was not reported (a 50 mm block on the lining 20 mm
  // from antenna 2 added two points to 13,000). Beyond the margin the lining is no candidate, and such
  // an object its own cluster with the blends near its foot that the lining's noise carries inside.
  ws.cluster_points.clear();
  ws.seeds.clear();
  ws.scales.clear();
  for (const auto& c : d.filter.candidates) {
    const auto& z = ws.zone[c.zone_index];
    ws.cluster_points.emplace_back(z.s_m, z.y_m, z.z_m);
    ws.seeds.push_back(c.seed ? 1 : 0);
    ws.scales.push_back(cluster::range_scale(cfg.cluster, z.ahead_m));
  }
  const auto& candidates = d.filter.candidates;
  const bool apart = std::any_of(candidates.begin(), candidates.end(), [](const cluster::Candidate& c) { return c.lining_inside; });
  const bool evidence = std::any_of(candidates.begin(), candidates.end(), [](const cluster::Candidate& c) { return c.evidence; });
  cluster::Clusters clusters = apart || evidence ? window_clusters(candidates, apart, cfg, ws)
                                                 : cluster::euclidean_clusters(ws.cluster_points, cfg.cluster, ws.seeds, ws.scales, cfg.threads);
  cluster::merge_fragments(clusters, ws.cluster_points, cfg.cluster);
  attach_evidence(candidates, cfg.cluster, ws, clusters);
  d.clusters = static_cast<int>(clusters.members.size());
  // 4. Features of each cluster.
  features::Context ctx{map, ws.zone, d.filter.candidates, &env, chainage_m, path.curvature_per_m};
  d.obstacles = features::describe(clusters, ctx, cfg.features, cfg.threads);
  features::absorb_blend_shadows(d.obstacles, cfg.features.shadow_reach_m);
  features::classify_chains(d.obstacles, cfg.features);
  features::absorb_strays(d.obstacles, cfg.features.stray_points, cfg.features.stray_reach_m);
  features::extend_thin_tops(d.obstacles);
  features::merge_lining_patches(d.obstacles, cfg.features);
  // 5. Blockers: clusters in the retraction corridors (noise-free by the same clustering).
  ws.cluster_points.clear();
  ws.scales.clear();
  for (const auto& z : ws.corridor) {
    ws.cluster_points.emplace_back(z.s_m, z.y_m, z.z_m);
    ws.scales.push_back(cluster::range_scale(cfg.cluster, z.ahead_m));
  }
  const cluster::Clusters blocking = cluster::euclidean_clusters(ws.cluster_points, cfg.cluster, {}, ws.scales, cfg.threads);
  for (const auto& members : blocking.members) {
    features::Obstacle b;
    b.points = static_cast<int>(members.size());
    double s_lo = INFINITY, s_hi = -INFINITY, ahead = INFINITY, dir = 0;
    ws.section.clear();
    for (uint32_t m : members) {
      const auto& z = ws.corridor[m];
      s_lo = std::min(s_lo, static_cast<double>(z.s_m));
      s_hi = std::max(s_hi, static_cast<double>(z.s_m));
      ahead = std::min(ahead, static_cast<double>(z.ahead_m));
      dir += z.direction;
      ws.section.emplace_back(z.y_m, z.z_m);
    }
    features::cover_section(ws.section, b.profile_yz_m);
    // At the arm's pose, of every point (the profile stands only within a cell's diagonal, 28 mm, of
    // them). At the working position the corridors' points lie beyond the watch distance, farther than
    // any obstacle's own: not computed (a frame part's 3000 points took 0.6 ms of the benchmark's 5).
    b.clearance_now_m = std::numeric_limits<double>::infinity();
    if (env.reported_retracted())
      for (const auto& q : ws.section) b.clearance_now_m = std::min(b.clearance_now_m, env.clearance_now_m(q.x(), q.y()));
    b.direction = static_cast<int8_t>(dir >= 0 ? 1 : -1);
    b.chainage_near_m = chainage_m + s_lo;
    b.chainage_far_m = chainage_m + s_hi;
    b.distance_ahead_m = ahead;
    d.blockers.push_back(std::move(b));
  }
  // An obstacle's parts in the corridors, at the arm's pose (features::include_corridor_parts): within
  // 0.15 m along the track (as the tracker's default gate), since one object's parts seen from
  // different distances span slightly different chainages (a frame is 0.25 m wide along the track).
  constexpr double kCorridorPartReach_m = 0.15;
  features::include_corridor_parts(d.obstacles, d.blockers, kCorridorPartReach_m);
  return d;
}

}  // namespace tg::pipeline
