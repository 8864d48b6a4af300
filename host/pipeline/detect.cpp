#include "host/pipeline/detect.hpp"

#include <algorithm>

namespace tg::pipeline {

Detection detect_obstacles(std::span<const densify::DensePoint> map, const envelope::SweptEnvelope& env,
                           const envelope::PathPrediction& path, double chainage_m, const DetectionConfig& cfg,
                           DetectionWorkspace& ws) {
  Detection d;
  const double band_m = env.config().monitor_band_m;
  const double watch_m = std::max({band_m, env.margin_m(), cfg.filter.lining_window_m});

  // 1. Envelope: the points of the zone ahead near the swept envelope, with their clearances.
  ws.zone.clear();
  // Exact distances are left to the filter, for the few points that may be candidates.
  d.sweep = env.sweep(map, path, watch_m, 0.0, ws.zone);
  if (d.sweep.non_finite > 0) {
    // A map with NaNs comes from a broken stage upstream: no guess, the caller commands the fail-safe.
    d.problem = "dense map has " + std::to_string(d.sweep.non_finite) + " non-finite point(s)";
    return d;
  }
  // 2. Spatial filter: inside the inflated envelope, or standing proud of the lining in the band.
  d.filter = cluster::spatial_filter(ws.zone, env, band_m, cfg.filter);
  // 3. Clustering, in track coordinates (along the path, across it).
  ws.cluster_points.clear();
  for (const auto& c : d.filter.candidates) {
    const auto& z = ws.zone[c.zone_index];
    ws.cluster_points.emplace_back(z.s_m, z.y_m, z.z_m);
  }
  const cluster::Clusters clusters = cluster::euclidean_clusters(ws.cluster_points, cfg.cluster);
  d.clusters = static_cast<int>(clusters.members.size());
  // 4. Features of each cluster.
  features::Context ctx{map, ws.zone, d.filter.candidates, &env, chainage_m, path.curvature_per_m};
  d.obstacles = features::describe(clusters, ctx, cfg.features);
  return d;
}

}  // namespace tg::pipeline
