#include "firmware/sim/sim_camera.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include "common/clock.hpp"
#include "common/config.hpp"
#include "firmware/sim/noise.hpp"

namespace tg::sim {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

// Value noise brought to [0, 1].
double noise3(const Eigen::Vector3d& q, uint64_t seed) { return 0.5 + 0.5 * value_noise(q, seed); }

// Concrete: a grey that varies at a few scales, darker stains, and dark joints between lining rings.
Eigen::Vector3d lining_colour(const Eigen::Vector3d& track, double joint_spacing_m) {
  const double coarse = noise3(track / 1.7, 11), mid = noise3(track / 0.35, 12), fine = noise3(track / 0.06, 13);
  double grey = 0.46 + 0.14 * (coarse - 0.5) + 0.10 * (mid - 0.5) + 0.08 * (fine - 0.5);
  if (coarse > 0.78) grey *= 1.0 - 1.6 * (coarse - 0.78);  // water stains where the coarse grain is darkest
  if (joint_spacing_m > 0) {
    double u = std::fmod(track.x(), joint_spacing_m);
    if (u < 0) u += joint_spacing_m;
    if (u < 0.015 || u > joint_spacing_m - 0.015) grey *= 0.35;
  }
  return {grey * 1.02, grey, grey * 0.95};  // slightly warm concrete
}

// OpenCV's radial-tangential distortion of normalised image coordinates.
Eigen::Vector2d distort(const Eigen::Vector2d& p, const std::array<double, 5>& k) {
  const double x = p.x(), y = p.y(), r2 = x * x + y * y;
  const double radial = 1 + k[0] * r2 + k[1] * r2 * r2 + k[4] * r2 * r2 * r2;
  return {x * radial + 2 * k[2] * x * y + k[3] * (r2 + 2 * x * x), y * radial + k[2] * (r2 + 2 * y * y) + 2 * k[3] * x * y};
}

// Inverse by fixed-point iteration, as cv::undistortPoints does.
Eigen::Vector2d undistort(const Eigen::Vector2d& d, const std::array<double, 5>& k) {
  Eigen::Vector2d p = d;
  for (int i = 0; i < 20; ++i) {
    const double x = p.x(), y = p.y(), r2 = x * x + y * y;
    const double radial = 1 + k[0] * r2 + k[1] * r2 * r2 + k[4] * r2 * r2 * r2;
    const Eigen::Vector2d tangential(2 * k[2] * x * y + k[3] * (r2 + 2 * x * x), k[2] * (r2 + 2 * y * y) + 2 * k[3] * x * y);
    p = (d - tangential) / radial;
  }
  return p;
}

// Linear light to an 8-bit value through a 2.2 gamma, by table (std::pow per pixel and channel
// would cost more than the ray cast).
double encode(double linear) {
  static const std::array<float, 4097> table = [] {
    std::array<float, 4097> t{};
    for (size_t i = 0; i < t.size(); ++i) t[i] = static_cast<float>(std::pow(static_cast<double>(i) / 4096.0, 1.0 / 2.2) * 255.0);
    return t;
  }();
  const double x = std::clamp(linear, 0.0, 1.0) * 4096.0;
  const auto i = std::min<size_t>(static_cast<size_t>(x), 4095);
  return table[i] + (x - static_cast<double>(i)) * (table[i + 1] - table[i]);
}

}  // namespace

SimCameraConfig SimCameraConfig::resolved() const {
  SimCameraConfig c = *this;
  if (c.fx_px <= 0) c.fx_px = 0.5 * c.width_px / std::tan(0.5 * c.horizontal_fov_deg * kDegToRad);
  if (c.fy_px <= 0) c.fy_px = c.fx_px;
  if (c.cx_px < 0) c.cx_px = 0.5 * (c.width_px - 1);
  if (c.cy_px < 0) c.cy_px = 0.5 * (c.height_px - 1);
  return c;
}

SimCameraConfig parse_sim_camera_config(config::Node& n) {
  SimCameraConfig c;
  c.width_px = static_cast<int>(n.integer("width_px", {16, 8192, "pixels"}, c.width_px));
  c.height_px = static_cast<int>(n.integer("height_px", {16, 8192, "pixels"}, c.height_px));
  c.frame_rate_hz = n.number("frame_rate_hz", {0.1, 120, "Hz"}, c.frame_rate_hz);
  c.exposure_us = n.number("exposure_us", {1, 1e6, "us"}, c.exposure_us);
  c.horizontal_fov_deg = n.number("horizontal_fov_deg", {5, 170, "deg"}, c.horizontal_fov_deg);
  c.fx_px = n.number("fx_px", {0, 1e5, "pixels (0: from horizontal_fov_deg)"}, c.fx_px);
  c.fy_px = n.number("fy_px", {0, 1e5, "pixels (0: as fx)"}, c.fy_px);
  c.cx_px = n.number("cx_px", {-1, 1e5, "pixels (-1: the image centre)"}, c.cx_px);
  c.cy_px = n.number("cy_px", {-1, 1e5, "pixels (-1: the image centre)"}, c.cy_px);
  const auto d = n.numbers("distortion", 5, {-10, 10, "k1 k2 p1 p2 k3"},
                           std::vector<double>(c.distortion.begin(), c.distortion.end()));
  std::copy(d.begin(), d.end(), c.distortion.begin());
  c.max_range_m = n.number("max_range_m", {1, 1000, "m"}, c.max_range_m);
  c.noise_dn = n.number("noise_dn", {0, 50, "digital numbers, 1 sigma"}, c.noise_dn);
  c.seed = static_cast<uint64_t>(n.integer("seed", {0, 1e15}, 1));
  n.finish();
  if (1e6 / c.frame_rate_hz < c.exposure_us) {
    throw config::Error(n.key_path("exposure_us"), std::to_string(c.exposure_us), "an exposure shorter than the frame period");
  }
  return c.resolved();
}

SimCamera::SimCamera(const TunnelWorld& world, const SimCameraConfig& config, const Eigen::Isometry3d& vehicle_from_camera,
                     const ConstantSpeedMotion& motion)
    : world_(world), config_(config.resolved()), vehicle_from_camera_(vehicle_from_camera), motion_(motion) {
  pixel_rays_.resize(static_cast<size_t>(config_.width_px) * static_cast<size_t>(config_.height_px));
  for (int v = 0; v < config_.height_px; ++v) {
    for (int u = 0; u < config_.width_px; ++u) {
      const Eigen::Vector2d d((u - config_.cx_px) / config_.fx_px, (v - config_.cy_px) / config_.fy_px);
      const Eigen::Vector2d p = undistort(d, config_.distortion);
      pixel_rays_[static_cast<size_t>(v) * config_.width_px + u] = Eigen::Vector3d(p.x(), p.y(), 1.0).normalized().cast<float>();
    }
  }
}

int64_t SimCamera::exposure_start_ns(int64_t n) const {
  return motion_.epoch_ns + static_cast<int64_t>(std::llround(static_cast<double>(n) * 1e9 / config_.frame_rate_hz));
}

std::optional<Eigen::Vector2d> SimCamera::project(const Eigen::Vector3d& p) const {
  if (p.z() <= 1e-6) return std::nullopt;
  const Eigen::Vector2d d = distort(Eigen::Vector2d(p.x() / p.z(), p.y() / p.z()), config_.distortion);
  return Eigen::Vector2d(config_.fx_px * d.x() + config_.cx_px, config_.fy_px * d.y() + config_.cy_px);
}

camera::CameraFrame SimCamera::render(int64_t n) {
  camera::CameraFrame f;
  f.exposure_start_ns = exposure_start_ns(n);
  f.exposure_ns = static_cast<int32_t>(config_.exposure_us * 1e3);
  f.width_px = config_.width_px;
  f.height_px = config_.height_px;
  f.format = camera::PixelFormat::kRgb8;
  f.data.resize(static_cast<size_t>(f.width_px) * static_cast<size_t>(f.height_px) * 3);

  // The picture is taken at mid-exposure (a 2 ms exposure at inspection speed blurs by 3 mm).
  const int64_t t = f.exposure_start_ns + f.exposure_ns / 2;
  const double s = motion_.chainage_at(t);
  const double reach = config_.max_range_m + 2.0;
  if (!region_ || !region_->covers(s - reach, s + reach)) region_ = world_.region(s, s - reach - 30.0, s + reach + 30.0);
  const WorldRegion& region = *region_;
  const Eigen::Isometry3d local_from_camera = world_.alignment().local_from_track_frame(region.s_ref(), s) * vehicle_from_camera_;
  const Eigen::Matrix3d rot = local_from_camera.linear();
  const Eigen::Vector3d origin = local_from_camera.translation();
  const double joint = world_.lining().joint_spacing_m;
  FastRandom noise(mix64(config_.seed ^ mix64(static_cast<uint64_t>(n) + 99)));
  for (size_t i = 0; i < pixel_rays_.size(); ++i) {
    const Eigen::Vector3d dir = rot * pixel_rays_[i].cast<double>();
    const auto hit = region.cast({origin, dir}, config_.max_range_m);
    Eigen::Vector3d colour = Eigen::Vector3d::Zero();
    if (hit) {
      const Eigen::Vector3d p_local = origin + hit->range_m * dir;
      Eigen::Vector3d albedo;
      if (hit->obstacle_id == 0) {
        albedo = lining_colour(world_.alignment().track_from_local(region.s_ref(), p_local), joint);
      } else {
        const double g = std::clamp(hit->reflectivity / 255.0, 0.05, 0.9);
        albedo = {g, g, g * 1.05};  // galvanised steel, dark cable sheaths: grey by reflectivity
      }
      // The lamp sits at the camera: Lambert's cosine and the inverse square, normalised so that the
      // lining 6 m away is well exposed.
      const double cos_inc = std::abs(hit->normal.dot(dir));
      const double light = 0.04 + 1.3 * cos_inc * std::min(1.0, 36.0 / (hit->range_m * hit->range_m));
      colour = albedo * light;
    }
    for (int c = 0; c < 3; ++c) {
      const double dn = encode(colour[c]) + (config_.noise_dn > 0 ? config_.noise_dn * noise.normal() : 0.0);
      f.data[3 * i + static_cast<size_t>(c)] = static_cast<uint8_t>(std::clamp(dn + 0.5, 0.0, 255.0));
    }
  }
  return f;
}

std::optional<camera::CameraFrame> SimCamera::next_frame(int timeout_ms) {
  if (next_ < 0) {
    // Join the run at the first exposure that starts now or later.
    const int64_t now_sim = motion_.sim_time_ns(clock::now_ns());
    const double period_ns = 1e9 / config_.frame_rate_hz;
    next_ = std::max<int64_t>(0, static_cast<int64_t>(std::ceil(static_cast<double>(now_sim - motion_.epoch_ns) / period_ns)));
  }
  // A frame is delivered when its exposure has ended (on the time-scaled clock).
  const int64_t ready_wall = motion_.wall_time_ns(exposure_start_ns(next_) + static_cast<int64_t>(config_.exposure_us * 1e3));
  const int64_t wait_ns = ready_wall - clock::now_ns();
  if (wait_ns > static_cast<int64_t>(timeout_ms) * clock::kNsPerMs) {
    std::this_thread::sleep_for(std::chrono::milliseconds(timeout_ms));
    return std::nullopt;
  }
  if (wait_ns > 0) std::this_thread::sleep_for(std::chrono::nanoseconds(wait_ns));
  // A camera that cannot keep up drops frames, as a real one does, rather than falling behind.
  const int64_t exposure_ns = static_cast<int64_t>(config_.exposure_us * 1e3);
  while (motion_.wall_time_ns(exposure_start_ns(next_ + 1) + exposure_ns) <= clock::now_ns()) {
    ++next_;
    ++counters_.lost;
  }
  camera::CameraFrame f = render(next_++);
  ++counters_.frames;
  return f;
}

}  // namespace tg::sim
