#include "tests/bench/registration/pcl_ndt.hpp"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/ndt.h>

#include <chrono>

namespace tg::bench {
namespace {

pcl::PointCloud<pcl::PointXYZ>::Ptr to_pcl(const std::vector<Eigen::Vector3d>& pts) {
  auto c = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  c->reserve(pts.size());
  for (const auto& p : pts) c->push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())));
  return c;
}

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

NdtResult pcl_ndt(const std::vector<Eigen::Vector3d>& target, const std::vector<Eigen::Vector3d>& source,
                  const Eigen::Isometry3d& guess, const NdtSettings& s) {
  const auto t = to_pcl(target);
  const auto src = to_pcl(source);
  NdtResult r;
  pcl::NormalDistributionsTransform<pcl::PointXYZ, pcl::PointXYZ> ndt;
  ndt.setResolution(static_cast<float>(s.resolution_m));
  ndt.setStepSize(s.step_size_m);
  ndt.setTransformationEpsilon(s.epsilon);
  ndt.setMaximumIterations(s.max_iterations);
  auto t0 = std::chrono::steady_clock::now();
  ndt.setInputTarget(t);
  r.target_ms = ms_since(t0);
  ndt.setInputSource(src);
  pcl::PointCloud<pcl::PointXYZ> aligned;
  t0 = std::chrono::steady_clock::now();
  ndt.align(aligned, guess.matrix().cast<float>());
  r.align_ms = ms_since(t0);
  r.converged = ndt.hasConverged();
  r.iterations = ndt.getFinalNumIteration();
  r.T_target_source.matrix() = ndt.getFinalTransformation().cast<double>();
  return r;
}

}  // namespace tg::bench
