// Registration accuracy on the real HDL-32E pair (../shared/data/real/hdl32_pair_koide3) against its
// two published estimates, which differ from each other by 1.9 cm and 0.23 deg: the tolerance is that
// spread plus a margin, the best this pair can show. Plus the exact cases the simulator gives.
#include "host/ego_motion/registration.hpp"

#include <gtest/gtest.h>

#include "host/ego_motion/downsample.hpp"
#include "host/tools/cloud_io/cloud_io.hpp"
#include "tests/support/test_env.hpp"

namespace tg::ego {
namespace {

std::vector<Eigen::Vector3d> in_range(const cloud_io::Cloud& c) {
  std::vector<Eigen::Vector3d> out;
  for (const auto& p : c.xyz_m) {
    if (p.allFinite() && p.norm() > 1.0 && p.norm() < 100.0) out.push_back(p);
  }
  return out;
}

RegistrationResult register_pair(const std::vector<Eigen::Vector3d>& target, const std::vector<Eigen::Vector3d>& source,
                                 const Eigen::Isometry3d& guess) {
  const auto target_ds = voxel_downsample(target, 0.1);
  std::vector<GaussianVoxelMap> maps;
  for (double v : {2.0, 1.0, 0.5}) {
    GaussianMapConfig c;
    c.voxel_m = v;
    maps.emplace_back(c);
    maps.back().update(target_ds, +1);
  }
  std::vector<const GaussianVoxelMap*> levels;
  for (const auto& m : maps) levels.push_back(&m);
  return align(voxel_downsample(source, 0.3), levels, guess, {});
}

TEST(Registration, RealHdl32PairAgreesWithBothPublishedEstimates) {
  const std::string dir = test::shared_data("real/hdl32_pair_koide3");
  TG_REQUIRE_SHARED_DATA(dir + "/251370668.pcd");
  const auto target = in_range(cloud_io::read_pcd(dir + "/251370668.pcd"));
  const auto source = in_range(cloud_io::read_pcd(dir + "/251371071.pcd"));
  ASSERT_GT(target.size(), 60'000u);
  const auto r = register_pair(target, source, Eigen::Isometry3d::Identity());
  EXPECT_TRUE(r.converged);
  for (const char* name : {"relative.txt", "relative_small_gicp.txt"}) {
    const auto reference = cloud_io::read_matrix4(dir + "/" + name);
    const auto e = cloud_io::pose_error(r.T_target_source, reference);
    EXPECT_LT(e.translation_m, 0.03) << name;
    EXPECT_LT(e.rotation_deg, 0.5) << name;
  }
  // A real urban scene constrains every direction.
  EXPECT_EQ(r.degeneracy.degenerate_count, 0);
  EXPECT_GT(r.inliers, r.points / 3);  // the scans overlap partly: ~45 % of the source are inliers
}

TEST(Registration, RecoversAKnownOffsetOfARealScanExactly) {
  // The scan against itself moved by a known transform: exact truth on real geometry.
  const std::string dir = test::shared_data("real/hdl32_pair_koide3");
  TG_REQUIRE_SHARED_DATA(dir + "/251370668.pcd");
  const auto target = in_range(cloud_io::read_pcd(dir + "/251370668.pcd"));
  Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
  truth.linear() = Eigen::AngleAxisd(0.02, Eigen::Vector3d(0.1, 0.2, 1).normalized()).toRotationMatrix();
  truth.translation() = Eigen::Vector3d(0.3, -0.2, 0.05);
  std::vector<Eigen::Vector3d> source;
  for (const auto& p : target) source.push_back(truth.inverse() * p);
  const auto r = register_pair(target, source, Eigen::Isometry3d::Identity());
  const auto e = cloud_io::pose_error(r.T_target_source, truth);
  EXPECT_LT(e.translation_m, 0.01);
  EXPECT_LT(e.rotation_deg, 0.05);
}

TEST(Registration, EmptyMapOrSourceGivesNoStepAndNoConvergence) {
  GaussianVoxelMap empty;
  std::vector<Eigen::Vector3d> pts(100, Eigen::Vector3d(1, 2, 3));
  Eigen::Isometry3d guess = Eigen::Isometry3d::Identity();
  guess.translation() = Eigen::Vector3d(5, 0, 0);
  const auto r = align(pts, {&empty}, guess, {});
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.inliers, 0);
  EXPECT_TRUE(r.T_target_source.isApprox(guess));
  const auto r2 = align({}, {&empty}, guess, {});
  EXPECT_EQ(r2.points, 0);
  EXPECT_TRUE(r2.T_target_source.isApprox(guess));
}

}  // namespace
}  // namespace tg::ego
