// Euclidean clustering: two points belong to one cluster when a chain of points joins them with each
// link shorter than the tolerance (what PCL's EuclideanClusterExtraction computes with a k-d tree).
// Here the neighbour search is a voxel grid of the tolerance's size (a fixed-radius search needs no
// tree: every neighbour lies in the 27 cells around a point's cell), and the chains are joined with a
// union-find, so the cost is one sort and a pass over neighbouring cell pairs (per band of the
// points' scales, below: each band in cells sized for its own tolerance).
//
// The metric may be anisotropic: the LiDAR's range noise lies along its beams, which run nearly along
// the track when they graze the lining ahead, so a small object's points scatter along the track by
// centimetres while two cables side by side stay apart across it. A separate along-track tolerance
// keeps the first together and the second split. Pure.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <span>
#include <vector>

namespace tg::config {
class Node;
}

namespace tg::cluster {

struct ClusterConfig {
  double tolerance_m = 0.02;        // link length across the track (y, z)
  double along_tolerance_m = 0.08;  // link length along the track (x / s)
  int min_points = 3;               // smaller clusters are dropped
  int max_points = 1'000'000;       // larger clusters are dropped (PCL's max_cluster_size)
  int min_seeds = 3;                // ... and those with fewer seed points (euclidean_clusters' seeds argument)
  // With approach-long evidence: a cluster of the window one seed short of min_seeds is kept when at
  // least this many evidence candidates join it (pipeline::detect_obstacles; 0: never).
  int evidence_seeds = 1;
  double evidence_proud_sigmas = 4.0;  // ... where it and its seeds stand this many lining spreads out of the lining
  double evidence_within_m = 10.0;  // ... and it lies within this distance ahead
  // Far ahead the map's points lie further apart (fixed angular spacing): beyond this distance ahead
  // both tolerances grow with it, up to max_range_scale times, so that a bracket 20 m ahead is one
  // cluster and not a scatter of fragments. Near, where two cables 5 cm apart can be told apart, they
  // stay as they are.
  double range_scale_from_m = 8.0;
  double max_range_scale = 2.5;
  // Fragments of one compact object (merge_fragments): clusters whose boxes come this close across
  // the track (and within along_tolerance_m along it) join when the joined box is still no larger
  // than fragment_max_m; 0: never.
  double fragment_gap_m = 0.04;
  double fragment_max_m = 0.25;
};

ClusterConfig parse_cluster_config(config::Node& node);

struct Clusters {
  std::vector<int32_t> label;                 // per point: cluster index, -1 if dropped
  std::vector<std::vector<uint32_t>> members;  // point indices of each cluster, largest first
};

// points: x along the track, y, z across it. seeds (optional, one per point): only clusters with at
// least min_seeds seed points are kept (support points join clusters but cannot make one).
// scales (optional, one per point, >= 1): a pair joins when nearer than the tolerances times the mean
// of the two scales (range_scale() of each point's distance ahead).
// threads: the bands of scale, and the slabs along the track of a large one, are linked on that
// many workers (the same clusters).
Clusters euclidean_clusters(std::span<const Eigen::Vector3f> points, const ClusterConfig& config,
                            std::span<const uint8_t> seeds = {}, std::span<const float> scales = {}, int threads = 1);
float range_scale(const ClusterConfig& config, double distance_ahead_m);

// A bracket 40 mm wide a few metres ahead collects a few dozen points, which the 20 mm link across
// the track (kept short so that two cables 50 mm apart stay two) splits into several clusters, each
// reported with the centroid and size of its part. Clusters whose boxes (x along, y, z across) nearly
// touch join while the joined box stays compact (fragment_max_m): cables and other long clusters are
// never joined this way, and neither is anything that would make an object larger than a bracket.
// Keeps the largest-first order and the labels.
void merge_fragments(Clusters& clusters, std::span<const Eigen::Vector3f> points, const ClusterConfig& config);

// Points that join clusters without linking any (approach-long evidence): each point of `joining`
// joins the cluster of the nearest clustered point within the link (euclidean_clusters' metric and
// scales; points and scales indexed as clusters.label), so they never join two clusters nor make
// one. Clusters keep their order; a point beyond every link stays unlabelled.
void attach_to_clusters(Clusters& clusters, std::span<const Eigen::Vector3f> points, std::span<const float> scales,
                        std::span<const uint32_t> joining, const ClusterConfig& config);
// The search alone: for each point of `joining`, the cluster it would join (-1: beyond every link).
std::vector<int32_t> nearest_clusters(const Clusters& clusters, std::span<const Eigen::Vector3f> points, std::span<const float> scales,
                                      std::span<const uint32_t> joining, const ClusterConfig& config);
// Drops the clusters whose keep[k] is false (their points unlabelled); the others keep their order.
void keep_clusters(Clusters& clusters, const std::vector<bool>& keep);

}  // namespace tg::cluster
