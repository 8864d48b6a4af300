// Degeneracy detection: a straight smooth tunnel leaves the along-track translation unobserved; a
// tunnel with features on its lining does not. Simulated with exact truth (tests/unit/ego/sim_tunnel).
#include "host/ego_motion/degeneracy.hpp"

#include <gtest/gtest.h>

#include "host/ego_motion/ego_motion.hpp"
#include "tests/unit/ego/sim_tunnel.hpp"

namespace tg::ego {
namespace {

constexpr uint8_t kAlongTrack = 1u << 3;  // translation along vehicle x

// Runs a few scans and returns the registration of the last one.
RegistrationResult last_registration(const test::SimTunnelConfig& c, int scans = 8) {
  test::SimTunnel sim(c);
  EgoMotion ego;
  RegistrationResult last;
  for (int k = 0; k < scans; ++k) {
    auto s = sim.scan(k);
    last = ego.update(std::move(s.scan), s.odometry).registration;
  }
  const auto& d = last.degeneracy;
  std::printf("eigenvalue ratios:");
  for (int i = 0; i < 6; ++i) std::printf(" %.2e", d.eigenvalues(i) / d.eigenvalues(5));
  std::printf("  degenerate axes 0x%02x\n", d.degenerate_axes);
  return last;
}

TEST(Degeneracy, StraightSmoothTunnelLeavesAlongTrackUnobserved) {
  test::SimTunnelConfig c;
  const auto r = last_registration(c);
  ASSERT_GT(r.inliers, 1000);
  EXPECT_GE(r.degeneracy.degenerate_count, 1);
  EXPECT_TRUE(r.degeneracy.degenerate_axes & kAlongTrack) << "along-track not found degenerate";
  // The along-track axis lies (almost) wholly in the unobserved subspace. (The vault seen alone is
  // an arc: the roll about its centre is unobserved too.)
  const auto U = r.degeneracy.eigenvectors.leftCols(r.degeneracy.degenerate_count);
  EXPECT_GT(U.row(3).squaredNorm(), 0.9);
}

TEST(Degeneracy, FeatureRichTunnelObservesAlongTrack) {
  test::SimTunnelConfig c;
  // A cantilever every metre and a bracket every 0.2 m: the lining is no longer a tube. (At the
  // usual 50 m cantilever spacing the along-track direction stays below the threshold: see the
  // benchmark's sim_straight_cantilevers row.)
  c.feature_spacing_m = 1.0;
  c.bracket_spacing_m = 0.2;
  const auto r = last_registration(c);
  ASSERT_GT(r.inliers, 1000);
  EXPECT_FALSE(r.degeneracy.degenerate_axes & kAlongTrack) << "along-track wrongly found degenerate";
}

TEST(Degeneracy, WellConditionedHessianHasNoDegenerateDirection) {
  Matrix6d H = Matrix6d::Identity();
  H.topLeftCorner<3, 3>() *= 100.0;  // rotations: 1/rad^2, at 10 m lever = 1/m^2 scaled
  const auto d = analyse_degeneracy(H, {});
  EXPECT_EQ(d.degenerate_count, 0);
  EXPECT_EQ(d.degenerate_axes, 0);
  // The step is then the full Gauss-Newton step.
  const Vector6d g = Vector6d::Ones();
  EXPECT_LT((observed_step(d, H, g, {}) + H.inverse() * g).norm(), 1e-9);
}

TEST(Degeneracy, StepHasNoComponentAlongADegenerateAxis) {
  Matrix6d H = Matrix6d::Identity();
  H.topLeftCorner<3, 3>() *= 100.0;
  H(3, 3) = 1e-6;  // x translation unobserved
  const auto d = analyse_degeneracy(H, {});
  EXPECT_EQ(d.degenerate_count, 1);
  EXPECT_EQ(d.degenerate_axes, kAlongTrack);
  Vector6d g = Vector6d::Ones();
  const Vector6d step = observed_step(d, H, g, {});
  EXPECT_NEAR(step(3), 0.0, 1e-12);
  EXPECT_NEAR(step(4), -1.0, 1e-9);
}

}  // namespace
}  // namespace tg::ego
