#include "host/pipeline/detect.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tg::pipeline {

double watch_distance_m(const envelope::EnvelopeConfig& envelope, const DetectionConfig& config) {
  return std::max({envelope.monitor_band_m, envelope.margin_m, config.filter.lining_window_m});
}

namespace {

// The clusters of the window's candidates (ws.cluster_points, seeds and scales hold every candidate's;
// evidence joins them afterwards: cluster::attach_to_clusters): those of a lining inside the margin
// (Candidate::lining_inside) and the rest each among themselves where apart, all together otherwise;
// members are candidate indices, largest cluster first, as euclidean_clusters gives them.
cluster::Clusters window_clusters(const std::vector<cluster::Candidate>& candidates, bool apart, const cluster::ClusterConfig& cfg,
                                  int threads, DetectionWorkspace& ws) {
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
    cluster::Clusters part = cluster::euclidean_clusters(ws.group_points, cfg, ws.group_seeds, ws.group_scales, threads);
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
  // A thin object a few metres ahead at 8-12 km/h shows the window two seeds, one short of a cluster
  // (a 7.6 mm bolt 68 mm proud was never reported at 12 km/h: the window held two of its returns and
  // the evidence two more). Such a cluster stands where evidence of frames that have left the window
  // confirms it: evidence_seeds of it join it (they never make one alone), it and they all stand well
  // out of the lining's noise, and it lies within evidence_within_m ahead (beyond, where that noise is
  // widest, such clusters doubled the false detections on a clean 1 km). The others are dropped
  // before merge_fragments: without a confirmed one, the clusters are exactly those of min_seeds.
  const bool corroborate = evidence && cfg.cluster.evidence_seeds > 0 && cfg.cluster.min_seeds > 1;
  cluster::ClusterConfig window_cfg = cfg.cluster;
  if (corroborate) {
    window_cfg.min_seeds = cfg.cluster.min_seeds - 1;
    window_cfg.min_points = std::min(cfg.cluster.min_points, window_cfg.min_seeds);
  }
  cluster::Clusters clusters = apart || evidence ? window_clusters(candidates, apart, window_cfg, cfg.threads, ws)
                                                 : cluster::euclidean_clusters(ws.cluster_points, cfg.cluster, ws.seeds, ws.scales, cfg.threads);
  if (evidence) {
    ws.group.clear();
    for (uint32_t k = 0; k < candidates.size(); ++k)
      if (candidates[k].evidence) ws.group.push_back(k);
  }
  if (corroborate) {
    // Only what stands out of the lining well beyond its noise corroborates, or is corroborated: the
    // lining's own noise tail makes two-seed clusters everywhere.
    auto clear = [&](const cluster::Candidate& c) { return c.proud_m >= cfg.cluster.evidence_proud_sigmas * c.lining_sigma_m; };
    ws.clear_evidence.clear();
    for (uint32_t k : ws.group)
      if (clear(candidates[k])) ws.clear_evidence.push_back(k);
    const std::vector<int32_t> nearest = cluster::nearest_clusters(clusters, ws.cluster_points, ws.scales, ws.clear_evidence, cfg.cluster);
    std::vector<int> joined(clusters.members.size(), 0);
    for (int32_t k : nearest)
      if (k >= 0) ++joined[static_cast<size_t>(k)];
    std::vector<bool> keep(clusters.members.size(), true);
    for (size_t k = 0; k < clusters.members.size(); ++k) {
      int seeds = 0, clear_seeds = 0;
      float ahead_m = INFINITY;
      for (uint32_t m : clusters.members[k]) {
        seeds += ws.seeds[m];
        clear_seeds += ws.seeds[m] && clear(candidates[m]) ? 1 : 0;
        ahead_m = std::min(ahead_m, ws.zone[candidates[m].zone_index].ahead_m);
      }
      const bool own = seeds >= cfg.cluster.min_seeds && static_cast<int>(clusters.members[k].size()) >= cfg.cluster.min_points;
      keep[k] = own || (clear_seeds == seeds && joined[k] >= cfg.cluster.evidence_seeds && ahead_m <= cfg.cluster.evidence_within_m);
    }
    cluster::keep_clusters(clusters, keep);
  }
  cluster::merge_fragments(clusters, ws.cluster_points, cfg.cluster);
  // Evidence joins the window's clusters, linking none of them (cluster::Candidate::evidence).
  if (evidence) cluster::attach_to_clusters(clusters, ws.cluster_points, ws.scales, ws.group, cfg.cluster);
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
