// Risk detection on one dense map, in the order of the architecture: envelope sweep -> spatial filter
// -> clustering -> features. The pipeline calls it once a cycle; the benchmark times exactly this.
// Pure (the envelope must be posed at the arm's reported retraction before).
#pragma once

#include <span>
#include <string>
#include <vector>

#include "host/cluster/euclidean_cluster.hpp"
#include "host/cluster/spatial_filter.hpp"
#include "host/densify/dense_window.hpp"
#include "host/envelope/sweep.hpp"
#include "host/features/describe.hpp"

namespace tg::pipeline {

struct DetectionConfig {
  cluster::FilterConfig filter;
  cluster::ClusterConfig cluster;
  features::FeatureConfig features;
  // Moving, fewer points than this near the envelope ahead of the leading end is no view, not a clear
  // path: no head at that end, or its heads blinded or looking elsewhere (safety.min_view_points; the
  // lining alone gives 70,000-150,000 there). 0: not checked.
  int min_view_points = 2000;
  // Workers for the stages that split into independent items (the sweep's parts of the map, the
  // clustering's bands and slabs, the features of each cluster): the host's `threads`. The obstacles
  // are the same for any number.
  int threads = 1;
};

struct Detection {
  envelope::SweepCounters sweep;
  cluster::FilterResult filter;
  int clusters = 0;
  std::vector<features::Obstacle> obstacles;  // one per cluster, largest first (not yet tracked or decided)
  // What lies in the actuators' retraction corridors (clusters of corridor points): not intruding, but
  // a retraction must not run into it (profile and chainage span only).
  std::vector<features::Obstacle> blockers;
  std::string problem;                        // why the map cannot be trusted, or shows nothing ahead ("" when it can)
};

// Buffers reused across cycles (no allocation in the steady state).
struct DetectionWorkspace {
  std::vector<envelope::ZonePoint> zone;
  std::vector<envelope::ZonePoint> corridor;
  std::vector<Eigen::Vector3f> cluster_points;
  std::vector<uint8_t> seeds;
  std::vector<float> scales;
  // The candidates clustered together (Candidate::lining_inside or not), and their points, seeds,
  // scales; then the evidence candidates that join the clusters.
  std::vector<uint32_t> group;
  std::vector<Eigen::Vector3f> group_points;
  std::vector<uint8_t> group_seeds;
  std::vector<float> group_scales;
  // The evidence candidates that may confirm a window cluster one seed short (well out of the lining).
  std::vector<uint32_t> clear_evidence;
  std::vector<Eigen::Vector2f> section;
};

// How far from the working-position envelope a point is looked at: the monitoring band, the margin
// or the lining model's window, whichever is widest.
double watch_distance_m(const envelope::EnvelopeConfig& envelope, const DetectionConfig& config);

Detection detect_obstacles(std::span<const densify::DensePoint> map, const envelope::SweptEnvelope& envelope,
                           const envelope::PathPrediction& path, double chainage_m, const DetectionConfig& config,
                           DetectionWorkspace& workspace);

}  // namespace tg::pipeline
