// A small, self-contained LiDAR-like dense map of a straight tunnel for the risk tests and the
// benchmark: the default double-track arch (radius 6.4 m, centre 2.5 m right of the track, 2.0 m above
// rail top), heads on the car roof casting random beams over a Horizon-like field of view, range noise
// along the beam that grows at grazing incidence (as the simulator's), and obstacles as boxes and
// round bars. Not the simulator (firmware/sim): the tests of the cores must not depend on it.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <vector>

#include "host/densify/dense_window.hpp"
#include "host/envelope/arm_envelope.hpp"

namespace tg::risk_test {

struct Box {
  Eigen::Vector3d lo, hi;  // axis-aligned, vehicle frame
};
struct Bar {
  Eigen::Vector3d p0;      // round bar along x from p0 to p0 + (length, 0, 0)
  double length_m, radius_m;
};

struct Head {
  Eigen::Vector3d origin_m{1.0, 0.6, 4.5};
  double pitch_up_deg = 20;
  double yaw_deg = 0;
};

struct SceneConfig {
  std::vector<Head> heads{Head{}, Head{{1.0, -0.6, 4.5}, 42, 0}};
  int frames = 10;
  int points_per_frame = 24'000;  // all heads together
  double speed_m_s = 1.389;       // 5 km/h: frame k is k * 0.1 s old, the heads were that much behind
  double range_sigma_m = 0.02;    // at the reference energy (80 % target at 20 m)
  double fov_h_deg = 81.7, fov_v_deg = 25.1;
  double max_range_m = 40;
  std::vector<Box> boxes;
  std::vector<Bar> bars;
  uint64_t seed = 7;
};

// The dense map (vehicle frame of the newest frame), frame_slot = age.
std::vector<densify::DensePoint> make_dense_map(const SceneConfig& scene);

// Points sampled on the surface of a round bar / a box (for the feature tests), with optional noise.
std::vector<Eigen::Vector3d> sample_bar_surface(const Eigen::Vector3d& p0, const Eigen::Vector3d& axis, double length_m,
                                                double radius_m, int n, double noise_m, uint64_t seed, bool visible_half_only = false,
                                                const Eigen::Vector3d& towards = Eigen::Vector3d::UnitZ());
std::vector<Eigen::Vector3d> sample_box_surface(const Eigen::Vector3d& size_m, int n, double noise_m, uint64_t seed);

// The demo host's envelope (deploy/config/demo/host.yaml): arm mast and three antennas whose outer
// faces follow the arch 100 mm from the lining.
envelope::EnvelopeConfig demo_envelope();

// The arch: its centre (y, z) and radius.
inline constexpr double kArchCentreY = -2.5, kArchCentreZ = 2.0, kArchRadius = 6.4;

}  // namespace tg::risk_test
