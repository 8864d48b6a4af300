// The simulated camera: its lens model is OpenCV's (checked against cv::projectPoints), its images
// show the world where the projection says, and its frames carry their exposure times.
#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include <cmath>

#include "common/config.hpp"
#include "firmware/sim/obstacle_builders.hpp"
#include "firmware/sim/sim_camera.hpp"

namespace tg::sim {
namespace {

// Camera looking along the track (camera z = vehicle x), tilted up by pitch_deg.
Eigen::Isometry3d forward_camera(double pitch_deg) {
  Eigen::Matrix3d cam_axes;
  cam_axes.col(0) = -Eigen::Vector3d::UnitY();  // camera x (right) = vehicle -y
  cam_axes.col(1) = -Eigen::Vector3d::UnitZ();  // camera y (down)  = vehicle -z
  cam_axes.col(2) = Eigen::Vector3d::UnitX();   // camera z (ahead) = vehicle x
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(-pitch_deg * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix() * cam_axes;
  t.translation() = Eigen::Vector3d(1.0, 0.0, 4.5);
  return t;
}

TEST(SimCamera, ProjectionIsOpenCvsPinholeWithDistortion) {
  const TunnelWorld w(default_double_track_section(), {});
  SimCameraConfig c;
  c.width_px = 800;
  c.height_px = 600;
  c.distortion = {-0.21, 0.05, 0.001, -0.0007, 0.01};
  const SimCamera cam(w, c, forward_camera(20), ConstantSpeedMotion{});
  const auto& r = cam.config();
  const cv::Matx33d k(r.fx_px, 0, r.cx_px, 0, r.fy_px, r.cy_px, 0, 0, 1);
  const std::vector<double> dist(r.distortion.begin(), r.distortion.end());
  std::vector<cv::Point3d> pts;
  for (int i = 0; i < 50; ++i) pts.emplace_back(0.03 * (i % 10 - 5), 0.04 * (i / 10 - 2), 1.0 + 0.1 * i);
  std::vector<cv::Point2d> ref;
  cv::projectPoints(pts, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), k, dist, ref);
  for (size_t i = 0; i < pts.size(); ++i) {
    const auto p = cam.project({pts[i].x, pts[i].y, pts[i].z});
    ASSERT_TRUE(p);
    EXPECT_NEAR(p->x(), ref[i].x, 1e-6);
    EXPECT_NEAR(p->y(), ref[i].y, 1e-6);
  }
  EXPECT_FALSE(cam.project({0, 0, -1}));
}

TEST(SimCamera, AnObstacleAppearsWhereTheProjectionPutsItAndFramesCarryTheirTimes) {
  const CrossSection section = default_double_track_section();
  // A dark plate (low reflectivity) 20 cm square on the vault 8 m ahead.
  Obstacle plate = make_raised_object(section, {9.0, 67.0, 0.2, 0.2, 0.05, false});
  plate.id = 4;
  plate.reflectivity = 8;
  const TunnelWorld w(section, {plate});
  ConstantSpeedMotion m;
  m.epoch_ns = 5'000'000'000;
  m.speed_m_s = 0;
  SimCameraConfig c;
  c.noise_dn = 0;
  c.frame_rate_hz = 20;
  const Eigen::Isometry3d mount = forward_camera(30);
  SimCamera cam(w, c, mount, m);
  const auto f = cam.render(3);
  EXPECT_EQ(f.exposure_start_ns, m.epoch_ns + 150'000'000);
  EXPECT_EQ(f.exposure_ns, 2'000'000);
  ASSERT_EQ(f.format, camera::PixelFormat::kRgb8);
  ASSERT_EQ(f.data.size(), static_cast<size_t>(640 * 480 * 3));
  // The plate's face centre, in the camera frame, and the lining 30 cm beside it along the arch.
  const Eigen::Vector3d face = plate.centre + Eigen::AngleAxisd(plate.roll_rad, Eigen::Vector3d::UnitX()) * Eigen::Vector3d(0, 0, 0.025);
  const auto pixel = cam.project(mount.inverse() * face);
  ASSERT_TRUE(pixel);
  auto grey = [&](const Eigen::Vector2d& px) {
    const int u = static_cast<int>(std::lround(px.x())), v = static_cast<int>(std::lround(px.y()));
    EXPECT_TRUE(u >= 0 && u < 640 && v >= 0 && v < 480);
    return static_cast<int>(f.data[3 * (static_cast<size_t>(v) * 640 + static_cast<size_t>(u)) + 1]);
  };
  const double a = 67.0 * M_PI / 180 + 0.3 / 6.4;
  const Eigen::Vector3d beside(9.0, section.arcs[0].centre.x() + 6.4 * std::cos(a), section.arcs[0].centre.y() + 6.4 * std::sin(a));
  const auto lining_pixel = cam.project(mount.inverse() * beside);
  ASSERT_TRUE(lining_pixel);
  EXPECT_LT(grey(*pixel) * 2, grey(*lining_pixel)) << "the dark plate should stand out against the lit lining";
}

TEST(SimCamera, ConfigurationIsValidated) {
  auto n = config::Node::parse("width_px: 1280\nheight_px: 720\ndistortion: [0.1, 0, 0, 0, 0]\nframe_rate_hz: 30\n");
  const SimCameraConfig c = parse_sim_camera_config(n);
  EXPECT_EQ(c.width_px, 1280);
  EXPECT_NEAR(c.cx_px, 639.5, 1e-12);
  EXPECT_GT(c.fx_px, 0);
  auto bad = config::Node::parse("distortion: [0.1, 0]\n");
  EXPECT_THROW(parse_sim_camera_config(bad), config::Error);
  auto slow = config::Node::parse("frame_rate_hz: 100\nexposure_us: 20000\n");
  try {
    parse_sim_camera_config(slow);
    FAIL();
  } catch (const config::Error& e) {
    EXPECT_EQ(e.key(), "exposure_us");
  }
}

}  // namespace
}  // namespace tg::sim
