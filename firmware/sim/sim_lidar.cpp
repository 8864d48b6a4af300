#include "firmware/sim/sim_lidar.hpp"

#include <tg/lidar_chunk.hpp>

#include <algorithm>
#include <array>
#include <cmath>

#include "common/config.hpp"
#include "firmware/sim/noise.hpp"

namespace tg::sim {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
constexpr int kPoseKnots = 64;             // poses per frame, interpolated between (train motion within a frame)
constexpr double kReferenceEnergy = 0.8 / (20.0 * 20.0);  // an 80 % target at 20 m: where range_sigma_m holds

// Where the footprint is sampled: a 3 x 7 grid over the beam's ellipse in units of its half widths
// (the cells inside it); each sample is weighted by the Gaussian beam, 1/e^2 at the edge.
struct FootprintSample {
  double u, v;
};
const std::vector<FootprintSample>& footprint() {
  static const std::vector<FootprintSample> f = [] {
    std::vector<FootprintSample> s;
    for (int i = -1; i <= 1; ++i) {
      for (int j = -3; j <= 3; ++j) {
        const double u = i * 2.0 / 3.0, v = j * 2.0 / 7.0;
        if (u * u + v * v <= 1.0) s.push_back({u, v});
      }
    }
    return s;
  }();
  return f;
}

double reflectance(uint8_t reflectivity) { return reflectivity / 150.0; }  // Livox: 0-150 diffuse 0-100 %

struct Echo {
  double t, w, energy;  // range, footprint weight, received energy (w * reflectance * cos / t^2)
  uint8_t reflectivity;
  int32_t id;
};

struct Return {
  double t, energy;
  uint8_t reflectivity;
  bool mixed;
};

}  // namespace

SimLidarConfig parse_sim_lidar_config(config::Node& n) {
  SimLidarConfig c;
  c.points_per_s = n.number("points_per_s", {1000, 2'000'000, "points/s"}, c.points_per_s);
  c.frame_rate_hz = n.number("frame_rate_hz", {1, 50, "Hz"}, c.frame_rate_hz);
  c.fov_horizontal_deg = n.number("fov_horizontal_deg", {1, 360, "deg"}, c.fov_horizontal_deg);
  c.fov_vertical_deg = n.number("fov_vertical_deg", {1, 180, "deg"}, c.fov_vertical_deg);
  c.range_sigma_m = n.number("range_sigma_m", {0, 1, "m"}, c.range_sigma_m);
  c.angular_sigma_deg = n.number("angular_sigma_deg", {0, 1, "deg"}, c.angular_sigma_deg);
  c.divergence_horizontal_deg = n.number("divergence_horizontal_deg", {0, 2, "deg"}, c.divergence_horizontal_deg);
  c.divergence_vertical_deg = n.number("divergence_vertical_deg", {0, 2, "deg"}, c.divergence_vertical_deg);
  c.min_range_m = n.number("min_range_m", {0, 10, "m"}, c.min_range_m);
  c.max_range_m = n.number("max_range_m", {1, 500, "m"}, c.max_range_m);
  c.return_separation_m = n.number("return_separation_m", {0.01, 10, "m"}, c.return_separation_m);
  const std::string mode = n.choice("return_mode", {"first", "strongest", "dual"}, std::string("first"));
  c.return_mode = mode == "first" ? ReturnMode::kFirst : mode == "strongest" ? ReturnMode::kStrongest : ReturnMode::kDual;
  c.false_alarm_ratio = n.number("false_alarm_ratio", {0, 0.1, "fraction of returns"}, c.false_alarm_ratio);
  c.seed = static_cast<uint64_t>(n.integer("seed", {0, 1e15}, 1));
  n.finish();
  if (c.min_range_m >= c.max_range_m) {
    throw config::Error(n.key_path("min_range_m"), std::to_string(c.min_range_m), "less than max_range_m");
  }
  return c;
}

SimLidar::SimLidar(const TunnelWorld& world, const SimLidarConfig& config, const Eigen::Isometry3d& vehicle_from_lidar,
                   const ConstantSpeedMotion& motion)
    : world_(world),
      config_(config),
      vehicle_from_lidar_(vehicle_from_lidar),
      motion_(motion),
      pattern_(config.fov_horizontal_deg, config.fov_vertical_deg, config.seed) {}

int64_t SimLidar::frame_start_ns(int64_t n) const {
  return motion_.epoch_ns + static_cast<int64_t>(std::llround(static_cast<double>(n) * 1e9 / config_.frame_rate_hz));
}

lidar::LidarFrame SimLidar::frame(int64_t n) {
  lidar::LidarFrame f;
  f.start_ns = frame_start_ns(n);
  f.duration_ns = static_cast<int32_t>(frame_start_ns(n + 1) - f.start_ns);
  const auto per_frame = static_cast<size_t>(std::llround(config_.points_per_s / config_.frame_rate_hz));
  f.points.reserve(config_.return_mode == ReturnMode::kDual ? 2 * per_frame : per_frame);
  FastRandom noise(mix64(config_.seed * 0x100000001b3ull ^ mix64(static_cast<uint64_t>(n))));

  // The train's chainage through the frame, and the part of the world the frame can see.
  std::array<double, kPoseKnots + 1> chainage{};
  double s_lo = INFINITY, s_hi = -INFINITY;
  for (int k = 0; k <= kPoseKnots; ++k) {
    chainage[static_cast<size_t>(k)] = motion_.chainage_at(f.start_ns + static_cast<int64_t>(f.duration_ns) * k / kPoseKnots);
    s_lo = std::min(s_lo, chainage[static_cast<size_t>(k)]);
    s_hi = std::max(s_hi, chainage[static_cast<size_t>(k)]);
  }
  const double reach = config_.max_range_m + std::max(vehicle_from_lidar_.translation().norm(), 1.0) + 1.0;
  if (!region_ || !region_->covers(s_lo - reach, s_hi + reach)) {
    region_ = world_.region(chainage[0], s_lo - reach - 30.0, s_hi + reach + 30.0);
  }
  const WorldRegion& region = *region_;
  std::array<Eigen::Vector3d, kPoseKnots + 1> origin;
  std::array<Eigen::Matrix3d, kPoseKnots + 1> rotation;
  std::array<double, kPoseKnots + 1> heading{};  // how far the curve has turned the train, rad
  for (size_t k = 0; k <= kPoseKnots; ++k) {
    const Eigen::Isometry3d pose = world_.alignment().local_from_track_frame(region.s_ref(), chainage[k]) * vehicle_from_lidar_;
    origin[k] = pose.translation();
    rotation[k] = pose.linear();
    heading[k] = (chainage[k] - region.s_ref()) * world_.alignment().curvature_per_m();
  }

  beams_.clear();
  pattern_.fill(static_cast<uint64_t>(n) * per_frame, per_frame, beams_);
  const double half_h = 0.5 * config_.divergence_horizontal_deg * kDegToRad;
  const double half_v = 0.5 * config_.divergence_vertical_deg * kDegToRad;
  const double footprint_per_m = std::max(half_h, half_v);
  const double angular_sigma = config_.angular_sigma_deg * kDegToRad;
  const double min_energy = 0.1 / (config_.max_range_m * config_.max_range_m);
  const auto& samples = footprint();
  std::vector<Echo> echoes;
  std::vector<Return> returns;

  for (size_t i = 0; i < per_frame; ++i) {
    ++counters_.beams;
    const auto offset_ns = static_cast<int32_t>(static_cast<double>(i) * f.duration_ns / static_cast<double>(per_frame));
    const double kf = static_cast<double>(i) * kPoseKnots / static_cast<double>(per_frame);
    const auto k = std::min(static_cast<size_t>(kf), static_cast<size_t>(kPoseKnots - 1));
    const double between = kf - static_cast<double>(k);
    const Eigen::Vector3d o = origin[k] + between * (origin[k + 1] - origin[k]);
    const Eigen::Matrix3d& r = rotation[k];
    // On a curve the train also turns between knots: a small rotation about z, to first order.
    const double turn = between * (heading[k + 1] - heading[k]);
    auto to_local = [&r, turn](const Eigen::Vector3d& v_lidar) {
      const Eigen::Vector3d v = r * v_lidar;
      return Eigen::Vector3d(v.x() - turn * v.y(), v.y() + turn * v.x(), v.z());
    };
    const Beam& b = beams_[i];
    // Tangent directions of the beam: d/d(azimuth), d/d(elevation).
    const Eigen::Vector3d& d = b.direction;
    const double cos_el = std::hypot(d.x(), d.y());
    const Eigen::Vector3d d_az(-d.y(), d.x(), 0.0);
    const Eigen::Vector3d d_el(-d.z() * d.x() / cos_el, -d.z() * d.y() / cos_el, cos_el);
    // The true beam leaves a little off the direction the sensor reports.
    const Eigen::Vector3d d_true = (d + angular_sigma * (noise.normal() * d_az + noise.normal() * d_el)).normalized();
    const Ray ray{o, to_local(d_true)};
    const auto centre = region.cast(ray, config_.max_range_m);

    returns.clear();
    if (centre && region.footprint_touches(ray, centre->range_m + config_.return_separation_m, footprint_per_m, 0.0)) {
      // The footprint meets an obstacle: cast it and let the echoes blend or separate by range.
      ++counters_.footprint_sampled;
      echoes.clear();
      // The grid is shifted at random within its cells for each beam, so that a thin object between
      // two rows of it is not missed by every beam alike (stratified sampling, no aliasing).
      const double ju = (noise.uniform() - 0.5) * (2.0 / 3.0), jv = (noise.uniform() - 0.5) * (2.0 / 7.0);
      double sample_weight = 0;
      for (const auto& s : samples) {
        const double u = s.u + ju, v = s.v + jv, w = std::exp(-2.0 * (u * u + v * v));
        sample_weight += w;
        const Eigen::Vector3d ds = (d_true + u * half_h * d_az + v * half_v * d_el).normalized();
        const Ray sub{o, to_local(ds)};
        const auto h = region.cast(sub, config_.max_range_m);
        if (!h) continue;
        const double cos_inc = std::max(std::abs(h->normal.dot(sub.direction)), 0.05);
        echoes.push_back({h->range_m, w, w * reflectance(h->reflectivity) * cos_inc / (h->range_m * h->range_m),
                          h->reflectivity, h->obstacle_id});
      }
      std::sort(echoes.begin(), echoes.end(), [](const Echo& a, const Echo& e) { return a.t < e.t; });
      for (size_t a = 0; a < echoes.size();) {
        size_t e = a + 1;
        while (e < echoes.size() && echoes[e].t - echoes[e - 1].t < config_.return_separation_m) ++e;
        double energy = 0, weighted_t = 0, weighted_refl = 0;
        bool mixed = false;
        for (size_t q = a; q < e; ++q) {
          energy += echoes[q].energy;
          weighted_t += echoes[q].energy * echoes[q].t;
          weighted_refl += echoes[q].w * echoes[q].reflectivity;
          mixed = mixed || echoes[q].id != echoes[a].id;
        }
        if (energy > 0) {
          returns.push_back({weighted_t / energy, energy / sample_weight,
                             static_cast<uint8_t>(std::clamp(weighted_refl / sample_weight, 1.0, 255.0)), mixed});
        }
        a = e;
      }
    } else if (centre) {
      const double cos_inc = std::max(std::abs(centre->normal.dot(ray.direction)), 0.05);
      returns.push_back({centre->range_m, reflectance(centre->reflectivity) * cos_inc / (centre->range_m * centre->range_m),
                         centre->reflectivity, false});
    }
    // Drop what the receiver cannot see, then pick what the return mode reports.
    returns.erase(std::remove_if(returns.begin(), returns.end(),
                                 [&](const Return& x) { return x.energy < min_energy || x.t < config_.min_range_m; }),
                  returns.end());
    if (returns.empty()) {
      ++counters_.lost;
      continue;
    }
    size_t strongest = 0;
    for (size_t q = 1; q < returns.size(); ++q)
      if (returns[q].energy > returns[strongest].energy) strongest = q;
    size_t picked[2] = {config_.return_mode == ReturnMode::kStrongest ? strongest : 0, strongest};
    const int count = config_.return_mode == ReturnMode::kDual && strongest != 0 ? 2 : 1;
    for (int q = 0; q < count; ++q) {
      const Return& x = returns[picked[q]];
      if (x.mixed) ++counters_.mixed;
      const double sigma = config_.range_sigma_m * std::clamp(std::sqrt(kReferenceEnergy / x.energy), 0.5, 3.0);
      double range = x.t + sigma * noise.normal();
      uint8_t refl = x.reflectivity;
      if (noise.uniform() < config_.false_alarm_ratio) {  // a return from nowhere, anywhere along the beam
        range = config_.min_range_m + noise.uniform() * (x.t - config_.min_range_m);
        refl = static_cast<uint8_t>(1 + noise.next() % 20);
      }
      if (range < config_.min_range_m) continue;
      const Eigen::Vector3f p = (d * range).cast<float>();
      f.points.push_back({p.x(), p.y(), p.z(), refl,
                          static_cast<uint8_t>(q == 0 ? tg::lidar_chunk::TAG_NORMAL : tg::lidar_chunk::TAG_SECOND_RETURN),
                          offset_ns});
    }
  }
  return f;
}

Eigen::Isometry3d map_from_vehicle(const TunnelWorld& world, const ConstantSpeedMotion& motion, int64_t t_ns) {
  return world.alignment().local_from_track_frame(0.0, motion.chainage_at(t_ns));
}

}  // namespace tg::sim
