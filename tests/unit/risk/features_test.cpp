// Features: PCA box of a rotated box, the volume of a cylinder (and the box's 27 % over-estimate).
#include "host/features/obb.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "host/pipeline/detect.hpp"
#include "tests/unit/risk/synthetic_tunnel.hpp"

namespace tg::features {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(OrientedBox, RotatedBoxGivesItsAxesAndEdges) {
  const Eigen::Vector3d size(0.40, 0.15, 0.06);
  const Eigen::Matrix3d rot = (Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(-0.4, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(0.25, Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
  const Eigen::Vector3d centre(12.0, -0.4, 7.6);
  std::vector<Eigen::Vector3d> pts;
  for (const auto& p : risk_test::sample_box_surface(size, 6000, 0.0, 5)) pts.push_back(rot * p + centre);
  // PCA alone: its axes are a fraction of a degree off the box's, which a 0.4 m edge turns into
  // millimetres on the others.
  const OrientedBox pca = pca_box(pts);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(pca.extent_m[k], size[k], 0.005) << k;
  // Refined (what the pipeline reports): edges within 1 mm.
  const OrientedBox b = fit_box(pts);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(b.extent_m[k], size[k], 0.001) << k;
  EXPECT_NEAR((b.centre_m - centre).norm(), 0.0, 0.005);
  // Axes: the box's own, up to sign (within 1 degree).
  for (int k = 0; k < 3; ++k) EXPECT_GT(std::abs(b.axes.col(k).dot(rot.col(k))), std::cos(kPi / 180)) << k;
  EXPECT_NEAR(b.axes.determinant(), 1.0, 1e-9);
  EXPECT_NEAR(b.volume_m3(), size.prod(), 0.03 * size.prod());
  // The quaternion maps the box's x axis to its largest edge.
  EXPECT_NEAR((b.rotation() * Eigen::Vector3d::UnitX() - b.axes.col(0)).norm(), 0, 1e-9);
}

TEST(Volume, CylinderVolumeWithinFivePercentWhereTheBoxIsOff27Percent) {
  // A 40 mm round bar, 0.6 m long, sampled all round (0.3 mm noise).
  const double r = 0.02, len = 0.6;
  const double truth = kPi * r * r * len;
  const auto pts = risk_test::sample_bar_surface({10, 0, 7}, Eigen::Vector3d(1, 0.3, 0.1), len, r, 3000, 0.0003, 9);
  const double box = pca_box(pts).volume_m3();
  EXPECT_NEAR(box / truth, 4 / kPi, 0.05);  // the box over-estimates a cylinder by 27 %
  const VolumeEstimate v = estimate_volume(pts, Eigen::Vector3d::Zero(), 0);
  EXPECT_TRUE(v.round);
  EXPECT_NEAR(v.volume_m3 / truth, 1.0, 0.05);
}

TEST(Volume, CableLyingOnTheLiningSeenFromOneSide) {
  // A 30 mm cable on the lining (normal -z: the lining is the vault above), only its lower half seen.
  const double r = 0.015, len = 1.2;
  const double truth = kPi * r * r * len;
  const Eigen::Vector3d normal(0, 0, -1);
  const auto pts = risk_test::sample_bar_surface({8, 0.2, 7.5 - r}, {1, 0, 0}, len, r, 2000, 0.0003, 4, true, normal);
  // The PCA box of the visible half is 2r x r x L = 0.64 of the cylinder ...
  EXPECT_LT(pca_box(pts).volume_m3(), 0.75 * truth);
  // ... with the lining (its top is 2r out of the lining) the estimate is within 5 %.
  const VolumeEstimate v = estimate_volume(pts, normal, 2 * r);
  EXPECT_TRUE(v.round);
  EXPECT_NEAR(v.volume_m3 / truth, 1.0, 0.05);
}

TEST(Volume, BoxIsNotRound) {
  const Eigen::Vector3d size(0.30, 0.12, 0.10);
  const auto pts = risk_test::sample_box_surface(size, 4000, 0.0005, 3);
  const VolumeEstimate v = estimate_volume(pts, Eigen::Vector3d::Zero(), 0);
  EXPECT_FALSE(v.round);
  EXPECT_NEAR(v.volume_m3 / size.prod(), 1.0, 0.05);
}

TEST(Position, TallBracketIsReportedAtItsVolumesCentreNotAtItsPointsMean) {
  // A bracket 40 x 40 mm, 150 mm out of the lining above antenna 2 (lining at (0.0, 7.891)), 6 m ahead:
  // the heads below see its inward face and its front, the band watches it from 20 mm above the
  // lining: the points' mean sits centimetres inwards of its centre.
  risk_test::SceneConfig scene;
  const double lining_z = 7.891, x0 = 6.75, h = 0.150;
  scene.boxes.push_back({{x0, -0.02, lining_z - h}, {x0 + 0.04, 0.02, lining_z + 0.02}});
  envelope::SweptEnvelope env(risk_test::demo_envelope());
  const auto map = risk_test::make_dense_map(scene);
  pipeline::DetectionWorkspace ws;
  const auto d = pipeline::detect_obstacles(map, env, {1, 0.0}, 100.0, pipeline::DetectionConfig{}, ws);
  ASSERT_GE(d.obstacles.size(), 1u);
  const auto& o = *std::max_element(d.obstacles.begin(), d.obstacles.end(), [](const auto& a, const auto& b) { return a.points < b.points; });
  EXPECT_EQ(o.obstacle_class, 1);  // raised object
  // Its centre: half way out of the lining (which is tilted 23 degrees here, so the inside part's
  // centre lies a few millimetres off the box's), in the middle of its 40 mm along the track.
  const Eigen::Vector3d centre(x0 + 0.02, 0.0, lining_z - 0.5 * h);
  // Out of the lining (here mostly z) to a few millimetres (the points' mean is 45 mm inwards); along
  // the track, where a 40 mm bracket's echoes are pure, the points' mean leans to its front face.
  EXPECT_NEAR(o.centroid_m.z(), centre.z(), 0.006) << (o.centroid_m - centre).transpose();
  EXPECT_LT((o.centroid_m - centre).norm(), 0.02) << (o.centroid_m - centre).transpose();
  EXPECT_NEAR(o.chainage_m, 100 + x0 + 0.02, 0.02);
}

TEST(Position, WideBracketIsReportedAtItsMiddleAlongTheTrackNotAtItsFace) {
  // A bracket 100 mm along the track, 150 mm across, 140 mm out of the lining above antenna 2, 6 m
  // ahead: its echoes are pure, from its face (most) and its top; the points' mean sits at the face's
  // side of its centre, 2-3 cm before it, and a square footprint would take it 150 mm thick (+50 % volume).
  risk_test::SceneConfig scene;
  const double lining_z = 7.891, x0 = 6.75, along = 0.10, across = 0.15, h = 0.14;
  scene.boxes.push_back({{x0, -0.5 * across, lining_z - h}, {x0 + along, 0.5 * across, lining_z + 0.02}});
  envelope::SweptEnvelope env(risk_test::demo_envelope());
  const auto map = risk_test::make_dense_map(scene);
  pipeline::DetectionWorkspace ws;
  const auto d = pipeline::detect_obstacles(map, env, {1, 0.0}, 100.0, pipeline::DetectionConfig{}, ws);
  ASSERT_GE(d.obstacles.size(), 1u);
  const auto& o = *std::max_element(d.obstacles.begin(), d.obstacles.end(), [](const auto& a, const auto& b) { return a.points < b.points; });
  EXPECT_EQ(o.obstacle_class, 1);  // raised object
  EXPECT_NEAR(o.chainage_m, 100 + x0 + 0.5 * along, 0.01);
  // Half way out of the lining, to 2 cm: the lining is tilted 23 degrees across it, so its top stands
  // 108-172 mm out of the lining, and the top is told by its highest part.
  EXPECT_NEAR(o.centroid_m.z(), lining_z - 0.5 * h, 0.02) << o.centroid_m.transpose();
  // Height x width x thickness of what is inside the tunnel (first order in the tilt: 0.1 x 0.15 x 0.14).
  EXPECT_NEAR(o.volume_m3 / (along * across * h), 1.0, 0.15) << o.volume_m3;
}

}  // namespace
}  // namespace tg::features
