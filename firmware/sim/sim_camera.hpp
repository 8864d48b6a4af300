// A simulated camera on a sensor head: renders the tunnel world through a pinhole lens with OpenCV's
// radial-tangential distortion (k1 k2 p1 p2 k3), as raw RGB8 frames with exposure timestamps, the way
// a real camera driver delivers them (the head encodes JPEG). The lining is textured (concrete with a
// relief, stains, and the dark joints between lining rings), obstacles are shaded by their
// reflectivity, and the light is the train's own lamp beside the camera (the tunnel is dark), so
// brightness falls with distance. Camera frame: x right, y down, z forward (OpenCV), posed in the
// vehicle frame by vehicle_from_camera.
#pragma once

#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "firmware/camera/camera_source.hpp"
#include "firmware/sim/motion.hpp"
#include "firmware/sim/tunnel_world.hpp"

namespace tg::config {
class Node;
}

namespace tg::sim {

struct SimCameraConfig {
  int width_px = 640;
  int height_px = 480;
  double frame_rate_hz = 10;
  double exposure_us = 2000;
  double horizontal_fov_deg = 70;      // sets fx when fx_px is 0
  double fx_px = 0, fy_px = 0;         // 0: from horizontal_fov_deg (square pixels)
  double cx_px = -1, cy_px = -1;       // < 0: the image centre
  std::array<double, 5> distortion{-0.08, 0.02, 0.0, 0.0, 0.0};  // k1 k2 p1 p2 k3 (a mild barrel)
  double max_range_m = 80;
  double noise_dn = 2.0;               // sensor noise, 1 sigma, in 8-bit digital numbers
  uint64_t seed = 1;

  // fx, fy, cx, cy filled in from the defaults above; everything a projection needs.
  SimCameraConfig resolved() const;
};

// Reads a camera's "sim" settings (keys as the fields above; distortion as a list of 5), from the
// defaults; finishes the node.
SimCameraConfig parse_sim_camera_config(config::Node& node);

class SimCamera final : public camera::CameraSource {
 public:
  // The world must outlive the camera.
  SimCamera(const TunnelWorld& world, const SimCameraConfig& config, const Eigen::Isometry3d& vehicle_from_camera,
            const ConstantSpeedMotion& motion);

  // Frame n, whose exposure starts at motion.epoch_ns + n / frame_rate (simulated time).
  camera::CameraFrame render(int64_t n);
  int64_t exposure_start_ns(int64_t n) const;
  // Pixel of a point in the camera frame, through the lens; nothing when behind the camera.
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& p_camera) const;
  const SimCameraConfig& config() const { return config_; }

  // CameraSource: frames in (time-scaled) real time, starting with the next exposure after now.
  std::optional<camera::CameraFrame> next_frame(int timeout_ms) override;
  camera::CameraCounters counters() const override { return counters_; }
  std::string driver() const override { return "sim"; }
  std::string device() const override { return "virtual tunnel camera"; }

 private:
  const TunnelWorld& world_;
  SimCameraConfig config_;
  Eigen::Isometry3d vehicle_from_camera_;
  ConstantSpeedMotion motion_;
  std::vector<Eigen::Vector3f> pixel_rays_;  // unit ray of each pixel centre, camera frame
  std::shared_ptr<const WorldRegion> region_;
  int64_t next_ = -1;
  camera::CameraCounters counters_;
};

}  // namespace tg::sim
