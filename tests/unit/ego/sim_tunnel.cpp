#include "tests/unit/ego/sim_tunnel.hpp"

#include <cmath>

#include "common/pose.hpp"

namespace tg::test {
namespace {

// A box standing on the arch at angle_deg about the arch centre, protruding by size.z (the same
// placement as the scenario files' on_lining).
sim::Obstacle on_lining(const sim::CrossSection& section, int32_t id, double chainage_m, double angle_deg,
                        const Eigen::Vector3d& size_m) {
  sim::Obstacle o;
  o.id = id;
  o.kind = "catenary_frame";
  o.shape = sim::ObstacleShape::kBox;
  o.half_extent_m = size_m / 2;
  const auto& arc = section.arcs.front();
  const double a = angle_deg * M_PI / 180.0;
  const Eigen::Vector2d radial(std::cos(a), std::sin(a));
  const Eigen::Vector2d yz = arc.centre + (arc.radius_m - o.half_extent_m.z()) * radial;
  o.centre = {chainage_m, yz.x(), yz.y()};
  o.roll_rad = std::atan2(radial.x(), -radial.y());
  return o;
}

}  // namespace

sim::Obstacle bracket_on_lining(int32_t id, double chainage_m, double angle_deg, const Eigen::Vector3d& size_m) {
  auto o = on_lining(sim::default_double_track_section(), id, chainage_m, angle_deg, size_m);
  o.kind = "raised_object";
  return o;
}

Eigen::Isometry3d demo_head_f1() { return pose::from_xyz_rpy({1.0, 0.6, 4.5}, {0, -20, 0}); }
Eigen::Isometry3d demo_head_f2() { return pose::from_xyz_rpy({1.0, -0.6, 4.5}, {0, -42, 0}); }

SimTunnel::SimTunnel(SimTunnelConfig config) : config_(std::move(config)) {
  if (config_.heads.empty()) config_.heads.push_back(demo_head_f1());
  const sim::CrossSection section = sim::default_double_track_section();
  std::vector<sim::Obstacle> obstacles;
  int32_t id = 1;
  const double from = config_.start_chainage_m - 20, to = config_.start_chainage_m + 2000;
  if (config_.feature_spacing_m > 0) {
    // A cantilever bracket crossing the vault (0.3 m deep) and its mast base on the side wall.
    for (double s = from; s < to; s += config_.feature_spacing_m) {
      obstacles.push_back(on_lining(section, id++, s, 60.0, {0.25, 0.8, 0.3}));
      obstacles.push_back(on_lining(section, id++, s, 110.0, {0.25, 0.8, 0.3}));
    }
  }
  if (config_.bracket_spacing_m > 0) {
    for (double s = from + 0.37; s < to; s += config_.bracket_spacing_m) {
      const double angle = 40.0 + std::fmod(s * 37.0, 100.0);  // spread over the arch
      obstacles.push_back(on_lining(section, id++, s, angle, {0.12, 0.12, 0.10}));
    }
  }
  for (auto o : config_.obstacles) {
    o.id = id++;
    obstacles.push_back(o);
  }
  sim::WorldConfig wc;
  wc.section = section;
  wc.obstacles = std::move(obstacles);
  if (config_.curve_radius_m > 0) wc.alignment = sim::Alignment(1.0 / config_.curve_radius_m);
  wc.lining.joint_spacing_m = config_.joint_spacing_m;
  world_ = std::make_unique<sim::TunnelWorld>(std::move(wc));
  motion_.epoch_ns = 1'000'000'000'000;
  motion_.start_chainage_m = config_.start_chainage_m;
  motion_.speed_m_s = config_.speed_m_s;
  motion_.direction = 1;
  for (size_t h = 0; h < config_.heads.size(); ++h) {
    sim::SimLidarConfig lc;
    lc.range_sigma_m = config_.range_sigma_m;
    lc.max_range_m = config_.max_range_m;
    lc.seed = config_.seed + 101 * h;
    lidars_.push_back(std::make_unique<sim::SimLidar>(*world_, lc, config_.heads[h], motion_));
  }
}

SimScan SimTunnel::scan(int64_t n) {
  SimScan s;
  int64_t end_ns = 0;
  std::vector<lidar::LidarFrame> frames;
  for (auto& l : lidars_) {
    frames.push_back(l->frame(n));
    end_ns = std::max(end_ns, frames.back().start_ns + frames.back().duration_ns);
  }
  s.scan.time_ns = end_ns;
  for (size_t h = 0; h < frames.size(); ++h) {
    const auto& f = frames[h];
    for (const auto& p : f.points) {
      s.scan.points_m.push_back(config_.heads[h] * Eigen::Vector3d(p.x_m, p.y_m, p.z_m));
      s.scan.dt_ns.push_back(static_cast<int32_t>(f.start_ns + p.time_offset_ns - end_ns));
    }
    s.points_per_head = static_cast<int>(f.points.size());
  }
  s.truth_world_from_vehicle = sim::map_from_vehicle(*world_, motion_, end_ns);
  s.odometry = odometry_at(end_ns);
  return s;
}

lidar::LidarFrame SimTunnel::head_frame(size_t h, int64_t n) { return lidars_.at(h)->frame(n); }

decision::Motion SimTunnel::odometry_at(int64_t t_ns) const {
  decision::Motion m;
  const double travelled = motion_.chainage_at(t_ns) - config_.start_chainage_m;
  m.valid = true;
  m.chainage_m = config_.start_chainage_m + config_.odometry_scale * travelled;
  m.speed_m_s = config_.odometry_scale * config_.speed_m_s;
  m.direction = 1;
  return m;
}

double SimTunnel::arch_residual_m(const Eigen::Vector3d& p) const {
  const auto& arc = world_->section().arcs.front();
  return arc.radius_m - (Eigen::Vector2d(p.y(), p.z()) - arc.centre).norm();
}

}  // namespace tg::test
