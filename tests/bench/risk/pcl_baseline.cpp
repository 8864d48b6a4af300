#include "tests/bench/risk/pcl_baseline.hpp"

#include <pcl/features/moment_of_inertia_estimation.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include <algorithm>

namespace tg::bench {
namespace {

pcl::PointCloud<pcl::PointXYZ>::Ptr to_pcl(const std::vector<Eigen::Vector3f>& pts) {
  auto c = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  c->reserve(pts.size());
  for (const auto& p : pts) c->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  return c;
}

std::vector<pcl::PointIndices> extract(const pcl::PointCloud<pcl::PointXYZ>::Ptr& cloud, double tol, int min_points,
                                       int max_points) {
  auto tree = pcl::make_shared<pcl::search::KdTree<pcl::PointXYZ>>();
  tree->setInputCloud(cloud);
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
  ec.setClusterTolerance(tol);
  ec.setMinClusterSize(min_points);
  ec.setMaxClusterSize(max_points);
  ec.setSearchMethod(tree);
  ec.setInputCloud(cloud);
  std::vector<pcl::PointIndices> clusters;
  ec.extract(clusters);
  return clusters;
}

}  // namespace

std::vector<PclCluster> pcl_cluster_and_describe(const std::vector<Eigen::Vector3f>& points, double tol, int min_points,
                                                 int max_points) {
  const auto cloud = to_pcl(points);
  std::vector<PclCluster> out;
  for (const auto& idx : extract(cloud, tol, min_points, max_points)) {
    auto part = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    for (int i : idx.indices) part->push_back((*cloud)[static_cast<size_t>(i)]);
    pcl::MomentOfInertiaEstimation<pcl::PointXYZ> moi;
    moi.setInputCloud(part);
    moi.compute();
    pcl::PointXYZ lo, hi, pos;
    Eigen::Matrix3f rot;
    moi.getOBB(lo, hi, pos, rot);
    PclCluster c;
    c.points = static_cast<int>(idx.indices.size());
    c.obb_size = Eigen::Vector3f(hi.x - lo.x, hi.y - lo.y, hi.z - lo.z);
    c.centre = Eigen::Vector3f(pos.x, pos.y, pos.z);
    out.push_back(c);
  }
  return out;
}

std::vector<int> pcl_cluster_sizes(const std::vector<Eigen::Vector3f>& points, double tol, int min_points, int max_points) {
  std::vector<int> sizes;
  for (const auto& idx : extract(to_pcl(points), tol, min_points, max_points)) sizes.push_back(static_cast<int>(idx.indices.size()));
  std::sort(sizes.rbegin(), sizes.rend());
  return sizes;
}

}  // namespace tg::bench
