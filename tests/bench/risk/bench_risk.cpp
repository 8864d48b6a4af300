// Risk-detection benchmark (issue 5): envelope sweep + spatial filter + clustering + features on a
// 240,000-point dense map (10 frames x 24,000 points of a LiDAR-like tunnel with obstacles), single
// thread, against PCL's EuclideanClusterExtraction + MomentOfInertiaEstimation in the same run:
//   ours      detect_obstacles(): sweep -> filter -> voxel-grid clustering -> features
//   PCL       the same sweep and filter, then PCL clustering (k-d tree) + MomentOfInertiaEstimation
// and, to load the neighbour search with more than the few hundred candidates, both clusterings on
// every watched point of the zone. Prints medians and ratios; --json writes them.
//   tg-bench-risk [--reps N] [--json FILE] [--smoke]
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <functional>
#include <vector>

#include "host/pipeline/detect.hpp"
#include "tests/bench/risk/pcl_baseline.hpp"
#include "tests/unit/risk/synthetic_tunnel.hpp"

namespace {

using namespace tg;
using Clock = std::chrono::steady_clock;

double ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

// CPU time of this thread: on a shared machine the wall time also counts the time other processes
// held the core; both are reported.
double thread_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
}

struct Stats {
  double median_ms = 0, p90_ms = 0, min_ms = 0;
};
Stats stats(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return {v[v.size() / 2], v[std::min(v.size() - 1, v.size() * 9 / 10)], v.front()};
}

risk_test::SceneConfig scene() {
  risk_test::SceneConfig s;
  const double lining_z = 7.891;  // the lining above antenna 2's outer face at y = 0
  // A bracket 140 mm proud of the lining 10 m ahead (inside antenna 2's envelope), a 5 x 60 mm bolt
  // 6 m ahead, a 20 mm cable standing 50 mm off the lining over antenna 2 from 8 to 14 m, a large
  // frame part reaching into antenna 3 at 15 m.
  s.boxes.push_back({{10.75, -0.05, lining_z - 0.14}, {10.85, 0.10, lining_z + 0.02}});
  s.boxes.push_back({{6.75, 0.20, lining_z - 0.06 - 0.05}, {6.755, 0.205, lining_z + 0.02}});
  s.bars.push_back({{8.75, -0.30, lining_z - 0.04}, 6.0, 0.010});
  s.boxes.push_back({{15.75, -2.10, 8.20}, {15.95, -1.80, 8.50}});
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"tg-bench-risk: envelope + filter + clustering + features vs PCL"};
  int reps = 50;
  std::string json_path;
  bool smoke = false, ours_only = false;
  app.add_option("--reps", reps, "repetitions (median reported)");
  app.add_option("--json", json_path, "write the figures as JSON");
  app.add_flag("--smoke", smoke, "a short run (ctest)");
  app.add_flag("--ours-only", ours_only, "time only this project's chain (for profiling)");
  CLI11_PARSE(app, argc, argv);
  if (smoke) reps = std::min(reps, 3);

  const auto map = risk_test::make_dense_map(scene());
  envelope::SweptEnvelope env(risk_test::demo_envelope());
  const envelope::PathPrediction path{1, 0.0};
  const pipeline::DetectionConfig cfg;
  pipeline::DetectionWorkspace ws;
  const double band = env.config().monitor_band_m;
  const double watch = std::max({band, env.margin_m(), cfg.filter.lining_window_m});
  const float sx = static_cast<float>(cfg.cluster.tolerance_m / cfg.cluster.along_tolerance_m);

  std::vector<double> t_ours_cpu, t_ours, t_sweep, t_filter, t_cluster, t_features, t_pcl_stage, t_zone_ours, t_zone_pcl;
  pipeline::Detection last;
  std::vector<bench::PclCluster> pcl_last;
  size_t zone_points = 0;
  std::vector<int> zone_ours_sizes, zone_pcl_sizes;
  for (int r = 0; r < reps; ++r) {
    // Ours, the whole chain as the pipeline calls it.
    const double cpu0 = thread_cpu_ms();
    auto a = Clock::now();
    last = pipeline::detect_obstacles(map, env, path, 100.0, cfg, ws);
    t_ours.push_back(ms(a, Clock::now()));
    t_ours_cpu.push_back(thread_cpu_ms() - cpu0);
    if (ours_only) continue;

    // The same chain stage by stage (for the breakdown and for PCL's inputs).
    std::vector<envelope::ZonePoint> zone;
    a = Clock::now();
    env.sweep(map, path, watch, 0.0, zone);
    auto b = Clock::now();
    const auto filtered = cluster::spatial_filter(zone, env, band, cfg.filter);
    auto c = Clock::now();
    std::vector<Eigen::Vector3f> pts;
    for (const auto& cand : filtered.candidates) {
      const auto& z = zone[cand.zone_index];
      pts.emplace_back(z.s_m, z.y_m, z.z_m);
    }
    const auto clusters = cluster::euclidean_clusters(pts, cfg.cluster);
    auto d = Clock::now();
    features::Context ctx{map, zone, filtered.candidates, &env, 100.0, 0.0};
    const auto obstacles = features::describe(clusters, ctx, cfg.features);
    auto e = Clock::now();
    t_sweep.push_back(ms(a, b));
    t_filter.push_back(ms(b, c));
    t_cluster.push_back(ms(c, d));
    t_features.push_back(ms(d, e));

    // PCL on the same candidates, in the same (anisotropically scaled) metric.
    std::vector<Eigen::Vector3f> scaled;
    for (const auto& p : pts) scaled.emplace_back(p.x() * sx, p.y(), p.z());
    a = Clock::now();
    pcl_last = bench::pcl_cluster_and_describe(scaled, cfg.cluster.tolerance_m, cfg.cluster.min_points, cfg.cluster.max_points);
    t_pcl_stage.push_back(ms(a, Clock::now()));

    // Both clusterings on every watched point of the zone: the neighbour search under load.
    std::vector<Eigen::Vector3f> all, all_scaled;
    for (const auto& z : zone) {
      all.emplace_back(z.s_m, z.y_m, z.z_m);
      all_scaled.emplace_back(z.s_m * sx, z.y_m, z.z_m);
    }
    zone_points = all.size();
    if (r < std::max(1, reps / 5)) {  // the slow PCL run: a fifth of the repetitions
      a = Clock::now();
      const auto ours = cluster::euclidean_clusters(all, cfg.cluster);
      t_zone_ours.push_back(ms(a, Clock::now()));
      a = Clock::now();
      zone_pcl_sizes = bench::pcl_cluster_sizes(all_scaled, cfg.cluster.tolerance_m, cfg.cluster.min_points, cfg.cluster.max_points);
      t_zone_pcl.push_back(ms(a, Clock::now()));
      zone_ours_sizes.clear();
      for (const auto& m : ours.members) zone_ours_sizes.push_back(static_cast<int>(m.size()));
    }
  }

  const Stats ours_cpu = stats(t_ours_cpu);
  if (ours_only) {
    std::printf("ours, whole chain on %zu points: wall median %.3f ms (min %.3f), thread CPU median %.3f ms (min %.3f)\n", map.size(),
                stats(t_ours).median_ms, stats(t_ours).min_ms, ours_cpu.median_ms, ours_cpu.min_ms);
    return 0;
  }
  const Stats ours = stats(t_ours), sweep = stats(t_sweep), filt = stats(t_filter), clus = stats(t_cluster),
              feat = stats(t_features), pcl = stats(t_pcl_stage), zo = stats(t_zone_ours), zp = stats(t_zone_pcl);
  const double ours_stage = clus.median_ms + feat.median_ms;
  const double pcl_total = sweep.median_ms + filt.median_ms + pcl.median_ms;
  std::printf("risk detection on a %zu-point dense map, %d repetitions, one thread (medians, ms)\n", map.size(), reps);
  std::printf("  ours   whole chain, wall             %8.3f  (p90 %.3f, min %.3f)   target <= 10 ms\n", ours.median_ms, ours.p90_ms,
              ours.min_ms);
  std::printf("         whole chain, thread CPU time  %8.3f  (p90 %.3f, min %.3f)\n", ours_cpu.median_ms, ours_cpu.p90_ms,
              ours_cpu.min_ms);
  std::printf("         sweep %.3f | filter %.3f | clustering %.3f | features %.3f\n", sweep.median_ms, filt.median_ms,
              clus.median_ms, feat.median_ms);
  std::printf("  PCL    sweep + filter (ours) + EuclideanClusterExtraction + MomentOfInertiaEstimation  %8.3f\n", pcl_total);
  std::printf("  clustering + features on %zu candidates: ours %.3f, PCL %.3f  -> PCL / ours = %.1fx\n",
              last.filter.candidates.size(), ours_stage, pcl.median_ms, pcl.median_ms / std::max(1e-6, ours_stage));
  std::printf("  whole chain: PCL-based / ours = %.2fx\n", pcl_total / std::max(1e-6, ours.median_ms));
  std::printf("  clustering all %zu watched points: ours %.3f, PCL %.3f  -> PCL / ours = %.1fx (clusters: %zu vs %zu, %s)\n",
              zone_points, zo.median_ms, zp.median_ms, zp.median_ms / std::max(1e-6, zo.median_ms), zone_ours_sizes.size(),
              zone_pcl_sizes.size(), zone_ours_sizes == zone_pcl_sizes ? "same sizes" : "DIFFERENT sizes");
  std::printf("  sweep: %lld points, %lld ahead, %lld watched, %lld in the corridors; filter: %zu candidates, %lld refined\n",
              static_cast<long long>(last.sweep.points), static_cast<long long>(last.sweep.ahead),
              static_cast<long long>(last.sweep.watched), static_cast<long long>(last.sweep.corridor), last.filter.candidates.size(),
              static_cast<long long>(last.filter.refined_points));
  std::printf("  obstacles: ours %zu, PCL clusters %zu\n", last.obstacles.size(), pcl_last.size());
  for (const auto& o : last.obstacles) {
    std::printf("    %5.2f m ahead  actuator %d  clearance %+5.0f mm  %4d points  box %.0f x %.0f x %.0f mm  %.1f cm3  class %d\n",
                o.distance_ahead_m, o.actuator, o.clearance_m * 1000, o.points, o.box.extent_m[0] * 1000, o.box.extent_m[1] * 1000,
                o.box.extent_m[2] * 1000, o.volume_m3 * 1e6, o.obstacle_class);
  }
  if (!json_path.empty()) {
    nlohmann::json j;
    j["map_points"] = map.size();
    j["reps"] = reps;
    j["ours_ms"] = {{"median", ours.median_ms}, {"p90", ours.p90_ms}, {"min", ours.min_ms}};
    j["ours_cpu_ms"] = {{"median", ours_cpu.median_ms}, {"p90", ours_cpu.p90_ms}, {"min", ours_cpu.min_ms}};
    j["stages_ms"] = {{"sweep", sweep.median_ms}, {"filter", filt.median_ms}, {"clustering", clus.median_ms}, {"features", feat.median_ms}};
    j["pcl_stage_ms"] = pcl.median_ms;
    j["pcl_chain_ms"] = pcl_total;
    j["candidates"] = last.filter.candidates.size();
    j["zone_points"] = zone_points;
    j["zone_clustering_ms"] = {{"ours", zo.median_ms}, {"pcl", zp.median_ms}};
    j["zone_clusters_equal"] = zone_ours_sizes == zone_pcl_sizes;
    j["obstacles"] = last.obstacles.size();
    std::ofstream(json_path) << j.dump(2) << "\n";
  }
  if (zone_ours_sizes != zone_pcl_sizes) {
    std::fprintf(stderr, "the two clusterings disagree on the zone points\n");
    return 1;
  }
  return 0;
}
