// Euclidean clustering: two points belong to one cluster when a chain of points joins them with each
// link shorter than the tolerance (what PCL's EuclideanClusterExtraction computes with a k-d tree).
// Here the neighbour search is a voxel grid of the tolerance's size (a fixed-radius search needs no
// tree: every neighbour lies in the 27 cells around a point's cell), and the chains are joined with a
// union-find, so the cost is one sort and a pass over neighbouring cell pairs.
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
};

ClusterConfig parse_cluster_config(config::Node& node);

struct Clusters {
  std::vector<int32_t> label;                 // per point: cluster index, -1 if dropped
  std::vector<std::vector<uint32_t>> members;  // point indices of each cluster, largest first
};

// points: x along the track, y, z across it.
Clusters euclidean_clusters(std::span<const Eigen::Vector3f> points, const ClusterConfig& config);

}  // namespace tg::cluster
