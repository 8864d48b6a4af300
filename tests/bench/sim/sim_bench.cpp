// tg-bench-sim: how fast the simulator makes LiDAR points, per core, for the heads of a rig, and
// whether that is real time for 8 heads x 240,000 points/s; also the camera's render time and the
// scan pattern's coverage and density against the Horizon's figures.
//
//   tg-bench-sim [--config-dir deploy/config/full-rig] [--seconds 3] [--skip-s 0] [--camera-frames 5] [--camera-ppm F]
// GCC 12 at -O2 reports a potential null dereference inside CLI11's detail::split as inlined into
// this file (a false positive in a system header's std::string); the rest of the project keeps it.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include <CLI/CLI.hpp>
#pragma GCC diagnostic pop

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "firmware/head/head_config.hpp"
#include "firmware/sim/scenario.hpp"
#include "firmware/sim/sim_camera.hpp"
#include "firmware/sim/sim_lidar.hpp"

namespace {

using namespace tg;

double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Fraction of the field of view, in cells the size of the beam footprint's long side, that at least
// one beam has hit after t seconds, for one head.
void coverage(const sim::SimLidarConfig& c) {
  const sim::ScanPattern pattern(c.fov_horizontal_deg, c.fov_vertical_deg, c.seed);
  const double cell = 0.28;  // deg: the beam's long footprint axis
  const int nh = static_cast<int>(std::ceil(c.fov_horizontal_deg / cell)), nv = static_cast<int>(std::ceil(c.fov_vertical_deg / cell));
  std::vector<char> hit(static_cast<size_t>(nh) * nv, 0);
  size_t covered = 0;
  uint64_t k = 0;
  std::printf("  coverage of the FOV in %.2f deg cells (Horizon's published figure at 0.1 s: comparable to a 64-line LiDAR):\n", cell);
  for (double t : {0.1, 0.2, 0.5, 1.0, 2.0}) {
    const auto until = static_cast<uint64_t>(t * c.points_per_s);
    for (; k < until; ++k) {
      const auto b = pattern.beam(k);
      const int i = std::clamp(static_cast<int>((b.azimuth_rad * 180 / M_PI + 0.5 * c.fov_horizontal_deg) / cell), 0, nh - 1);
      const int j = std::clamp(static_cast<int>((b.elevation_rad * 180 / M_PI + 0.5 * c.fov_vertical_deg) / cell), 0, nv - 1);
      char& h = hit[static_cast<size_t>(j) * nh + i];
      if (!h) ++covered;
      h = 1;
    }
    std::printf("    %.1f s: %5.1f %%\n", t, 100.0 * static_cast<double>(covered) / static_cast<double>(hit.size()));
  }
  std::printf("  density: %.1f points/deg^2 per 0.1 s frame (%.0f points over %.1f x %.1f deg)\n",
              c.points_per_s / c.frame_rate_hz / (c.fov_horizontal_deg * c.fov_vertical_deg), c.points_per_s / c.frame_rate_hz,
              c.fov_horizontal_deg, c.fov_vertical_deg);
}

int run(int argc, char** argv) {
  CLI::App app{"tg-bench-sim: simulated LiDAR points/s per core"};
  std::string dir = std::string(TG_SOURCE_DIR) + "/deploy/config/full-rig";
  double seconds = 3.0, skip_s = 0.0;
  int camera_frames = 5;
  std::string camera_ppm;
  app.add_option("--config-dir", dir, "folder with the rig's head-*.yaml (their scenario is the world)");
  app.add_option("--seconds", seconds, "simulated seconds per head");
  app.add_option("--skip-s", skip_s, "start this many simulated seconds into the run");
  app.add_option("--camera-frames", camera_frames, "camera frames to render (0: none)");
  app.add_option("--camera-ppm", camera_ppm, "write the last camera frame to this file (binary PPM)");
  CLI11_PARSE(app, argc, argv);

  std::vector<head::HeadConfig> heads;
  std::set<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const auto name = e.path().filename().string();
    if (name.rfind("head-", 0) == 0 && e.path().extension() == ".yaml") files.insert(e.path().string());
  }
  for (const auto& f : files) heads.push_back(head::load_head_config(f));
  if (heads.empty() || heads.front().scenario_path.empty()) {
    std::fprintf(stderr, "no head-*.yaml with a scenario in %s\n", dir.c_str());
    return 2;
  }
  sim::Scenario scenario = sim::load_scenario(heads.front().scenario_path);  // the rig's world, as its heads name it
  scenario.motion.epoch_ns = 0;
  const sim::TunnelWorld world(scenario.world_config());
  std::printf("scenario '%s': %zu heads, %.1f simulated s each, from %.1f s\n", scenario.name.c_str(), heads.size(), seconds, skip_s);

  int64_t points = 0, beams = 0, sampled = 0, mixed = 0, lost = 0;
  double cpu = 0, demanded_pts_s = 0;
  for (const auto& h : heads) {
    sim::SimLidar lidar(world, h.lidar.sim, h.lidar.vehicle_from_lidar, scenario.motion);
    const auto first = static_cast<int64_t>(skip_s * h.lidar.sim.frame_rate_hz);
    const auto frames = static_cast<int64_t>(seconds * h.lidar.sim.frame_rate_hz);
    lidar.frame(first);  // build the region outside the measurement, as a running head has it
    const double t0 = thread_cpu_s();
    int64_t head_points = 0;
    for (int64_t n = first + 1; n <= first + frames; ++n) head_points += static_cast<int64_t>(lidar.frame(n).points.size());
    const double dt = thread_cpu_s() - t0;
    const auto& c = lidar.counters();
    std::printf("  head %-3s %8.0f points/s per core  (%.1f %% of beams footprint-sampled, %.2f %% mixed, %.2f %% lost)\n",
                h.head_id.c_str(), static_cast<double>(head_points) / dt, 100.0 * c.footprint_sampled / c.beams,
                100.0 * c.mixed / c.beams, 100.0 * c.lost / c.beams);
    points += head_points;
    cpu += dt;
    beams += c.beams;
    sampled += c.footprint_sampled;
    mixed += c.mixed;
    lost += c.lost;
    demanded_pts_s += h.lidar.sim.points_per_s;
  }
  const double rate = static_cast<double>(points) / cpu;
  std::printf("all heads: %.0f points/s per core; real time for these %zu heads (%.0f points/s) needs %.2f cores\n", rate,
              heads.size(), demanded_pts_s, demanded_pts_s / rate);
  std::printf("  target: 8 x 240,000 = 1,920,000 points/s in well under one core of this machine's two\n");
  coverage(heads.front().lidar.sim);

  if (camera_frames > 0) {
    sim::SimCameraConfig cc;
    const Eigen::Isometry3d vehicle_from_camera = heads.front().lidar.vehicle_from_lidar *
                                                  Eigen::Isometry3d(Eigen::Matrix3d((Eigen::Matrix3d() << 0, 0, 1, -1, 0, 0, 0, -1, 0).finished()));
    sim::SimCamera cam(world, cc, vehicle_from_camera, scenario.motion);
    cam.render(0);
    const double t0 = thread_cpu_s();
    for (int i = 1; i <= camera_frames; ++i) cam.render(i);
    const double per = (thread_cpu_s() - t0) / camera_frames;
    std::printf("camera %dx%d: %.1f ms per frame per core; %.1f fps per core\n", cam.config().width_px, cam.config().height_px,
                per * 1e3, 1.0 / per);
    if (!camera_ppm.empty()) {
      const auto f = cam.render(camera_frames);
      std::FILE* out = std::fopen(camera_ppm.c_str(), "wb");
      if (out == nullptr) return 1;
      std::fprintf(out, "P6\n%d %d\n255\n", f.width_px, f.height_px);
      std::fwrite(f.data.data(), 1, f.data.size(), out);
      std::fclose(out);
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return run(argc, argv); }
