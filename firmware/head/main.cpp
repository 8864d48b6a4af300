// tg-head: one process per sensor head. Reads its drivers' data and publishes it over LCM; it never
// decides anything. See firmware/README.md.
#include <spdlog/spdlog.h>
#include <tg/device_status.hpp>
#include <tg/heartbeat.hpp>

#include <CLI/CLI.hpp>

#include <atomic>
#include <memory>
#include <mutex>
#include <thread>

#include "common/bus.hpp"
#include "common/clock.hpp"
#include "common/heartbeat.hpp"
#include "common/process.hpp"
#include "firmware/head/camera_publisher.hpp"
#include "firmware/head/head_config.hpp"
#include "firmware/head/lidar_chunker.hpp"
#include "firmware/head/sources.hpp"
#include "firmware/can/can_bus.hpp"
#include "firmware/time/ptp_monitor.hpp"
#include "firmware/sim/scenario.hpp"
#include "proto/channels.hpp"

namespace {

using namespace tg;

struct LidarStats {
  std::atomic<int64_t> frames{0};
  std::atomic<int64_t> chunks{0};
  std::atomic<int64_t> last_frame_monotonic_ns{0};
  // The driver's counters, copied by the LiDAR thread (drivers are not thread-safe).
  std::mutex mutex;
  lidar::SourceCounters counters;
  std::string driver, device;
};

// PTP as a device: packets = management answers, lost = requests unanswered, malformed = bad
// answers, restarts = steps of this computer's clock.
tg::device_status ptp_status(const std::string& head_id, const std::string& uds, const timing::PtpStatus& p,
                             const timing::PtpMonitorConfig& cfg) {
  tg::device_status s{};
  s.timestamp_ns = clock::now_ns();
  s.head_id = head_id;
  s.kind = tg::device_status::KIND_PTP;
  s.driver = "ptp4l";
  s.device = uds;
  const bool synced = p.port_state == timing::PortState::kSlave || p.port_state == timing::PortState::kMaster;
  s.state = !p.reachable ? tg::device_status::STATE_LOST
            : (!synced || (p.offset_valid && std::llabs(p.offset_ns) > cfg.offset_warn_ns)) ? tg::device_status::STATE_DEGRADED
                                                                                        : tg::device_status::STATE_OK;
  s.detail = p.detail;
  s.packets = p.responses;
  s.lost = std::max<int64_t>(0, p.requests - p.responses - 2);  // the last two may still be in flight
  s.malformed = p.malformed;
  s.frames = p.responses;
  s.restarts = p.clock_steps;
  return s;
}

// CAN as a device: packets = frames received, malformed = unparsable or implausible, frames =
// odometry samples, restarts = bus-off recoveries and reopenings.
tg::device_status can_status(const std::string& head_id, const can::CanOdometrySource& src, int64_t last_sample_monotonic_ns,
                             int64_t& last_problems) {
  const auto b = src.bus_counters();
  const auto d = src.decoder_counters();
  tg::device_status s{};
  s.timestamp_ns = clock::now_ns();
  s.head_id = head_id;
  s.kind = tg::device_status::KIND_CAN;
  s.driver = src.driver();
  s.device = src.device();
  const bool ok = last_sample_monotonic_ns != 0 && clock::monotonic_ns() - last_sample_monotonic_ns < clock::kNsPerS;
  const int64_t problems = b.error_frames + b.malformed + d.implausible + d.out_of_order;
  s.state = !ok ? tg::device_status::STATE_LOST : problems > last_problems ? tg::device_status::STATE_DEGRADED : tg::device_status::STATE_OK;
  const std::string problem = !b.last_problem.empty() ? b.last_problem : d.last_problem;
  s.detail = !ok ? "no odometry" + (problem.empty() ? "" : "; last: " + problem) : problems > last_problems ? problem : "";
  last_problems = problems;
  s.packets = b.frames;
  s.lost = b.bus_off;
  s.reordered = d.out_of_order;
  s.malformed = b.malformed + d.implausible;
  s.frames = d.samples;
  s.restarts = b.restarts;
  return s;
}

tg::device_status camera_status(const std::string& head_id, const head::CameraStatus& c, int64_t& last_problems) {
  tg::device_status s{};
  s.timestamp_ns = clock::now_ns();
  s.head_id = head_id;
  s.kind = tg::device_status::KIND_CAMERA;
  s.driver = c.driver;
  s.device = c.device;
  const int64_t now = clock::monotonic_ns();
  const bool ok = c.last_published_monotonic_ns != 0 && now - c.last_published_monotonic_ns < 2 * clock::kNsPerS;
  const int64_t problems = c.counters.lost + c.counters.malformed + c.encode_failures;
  s.state = !ok ? tg::device_status::STATE_LOST : problems > last_problems ? tg::device_status::STATE_DEGRADED : tg::device_status::STATE_OK;
  s.detail = !ok ? "no image" + (c.last_problem.empty() ? "" : "; last: " + c.last_problem) : problems > last_problems ? c.last_problem : "";
  last_problems = problems;
  s.packets = c.counters.frames;
  s.lost = c.counters.lost;
  s.reordered = c.counters.resent;  // GigE Vision: packets recovered by resend (out of their order)
  s.malformed = c.counters.malformed + c.encode_failures;
  s.frames = c.published;
  s.restarts = c.counters.restarts;
  return s;
}

int run_head(int argc, char** argv) {
  CLI::App app{"tg-head: sensor-head process (LiDAR, camera, CAN) publishing over LCM"};
  std::string config_path;
  int64_t epoch_ns = 0;
  bool check_only = false;
  app.add_option("--config", config_path, "head configuration file (YAML)")->required();
  app.add_option("--sim-epoch-ns", epoch_ns,
                 "PTP time at which the simulated train is at the scenario's start chainage; every process of "
                 "one simulated run must get the same value (default: now)");
  app.add_flag("--check-config", check_only, "validate the configuration and exit");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? process::kExitOk : process::kExitConfig;
  }

  const head::HeadConfig cfg = head::load_head_config(config_path);
  spdlog::set_level(spdlog::level::from_str(cfg.log_level));
  std::unique_ptr<sim::TunnelWorld> world;
  sim::ConstantSpeedMotion motion;
  sim::OdometryErrors odometry_errors;
  if (!cfg.scenario_path.empty()) {
    sim::Scenario scenario = sim::load_scenario(cfg.scenario_path);
    motion = scenario.motion;
    motion.epoch_ns = epoch_ns != 0 ? epoch_ns : clock::now_ns();
    world = std::make_unique<sim::TunnelWorld>(scenario.world_config());
    odometry_errors = scenario.odometry;
    spdlog::info("scenario '{}': {} obstacles, {:.1f} km/h from chainage {:.1f} m", scenario.name,
                 scenario.obstacles.size(), motion.speed_m_s * 3.6, motion.start_chainage_m);
  }
  if (check_only) {
    spdlog::info("configuration {} is valid", config_path);
    return process::kExitOk;
  }

  Bus bus(cfg.lcm_url);
  const int64_t boot_ns = clock::now_ns();
  const head::SimContext sim_context{world.get(), motion, odometry_errors};
  std::unique_ptr<lidar::LidarSource> lidar_source = head::make_lidar_source(cfg, sim_context);
  std::unique_ptr<can::OdometrySource> odometry = head::make_odometry_source(cfg, sim_context);

  const std::string lidar_channel = channel::lidar(cfg.head_id);
  LidarStats stats;
  std::thread lidar_thread([&] {
    head::FrameIdentity id{cfg.head_id, boot_ns, 0, cfg.lidar.vehicle_from_lidar};
    while (!process::stop_requested()) {
      auto frame = lidar_source->next_frame(100);
      {
        const std::lock_guard lock(stats.mutex);
        stats.counters = lidar_source->counters();
        stats.device = lidar_source->device();
      }
      if (!frame) {
        if (lidar_source->finished()) {
          spdlog::info("lidar: {} finished; stopping", lidar_source->device());
          process::request_stop();
        }
        continue;
      }
      for (const auto& chunk : head::chunk_frame(*frame, id)) bus.publish(lidar_channel, chunk);
      ++id.frame_id;
      stats.frames.fetch_add(1);
      stats.last_frame_monotonic_ns.store(clock::monotonic_ns());
    }
  });

  stats.driver = lidar_source->driver();
  stats.device = lidar_source->device();
  std::unique_ptr<head::CameraPublisher> camera;
  std::thread camera_thread;
  if (auto source = head::make_camera_source(cfg, sim_context)) {
    camera = std::make_unique<head::CameraPublisher>(bus, cfg, boot_ns, std::move(source));
    camera_thread = std::thread([&] { camera->run(); });
  }
  int64_t camera_problems = 0;
  int64_t can_problems = 0, last_odometry_monotonic_ns = 0;
  auto* can_odometry = dynamic_cast<can::CanOdometrySource*>(odometry.get());
  const std::string arm_can_channel = channel::arm_can(cfg.head_id);
  std::unique_ptr<timing::PtpMonitor> ptp;
  if (cfg.ptp) ptp = std::make_unique<timing::PtpMonitor>(*cfg.ptp);
  int64_t clock_steps_seen = 0, last_clock_step_monotonic_ns = 0;

  HeartbeatPublisher heartbeat(bus, "tg-head", "HEAD", cfg.head_id,
                               static_cast<int64_t>(1e9 / cfg.heartbeat_hz));
  // A simulated run faster than real time keeps the odometry rate in simulated time.
  const double odom_time_scale = cfg.odometry.driver == "sim" ? motion.time_scale : 1.0;
  const int64_t odom_period_ns = static_cast<int64_t>(1e9 / (cfg.odometry.rate_hz * odom_time_scale));
  int64_t next_odom = clock::monotonic_ns(), next_status = clock::monotonic_ns();
  int64_t last_problem_count = 0;
  spdlog::info("head {} publishing {} ({} lidar){}", cfg.head_id, lidar_channel, lidar_source->driver(),
               odometry ? " and TG_ODOM" : "");
  while (process::sleep_ms(5)) {
    const int64_t now = clock::monotonic_ns();
    if (odometry && now >= next_odom) {
      if (auto m = odometry->sample(clock::now_ns())) {
        bus.publish(channel::kOdometry, *m);
        last_odometry_monotonic_ns = now;
      }
      if (can_odometry) {
        if (auto a = can_odometry->arm_sample()) bus.publish(arm_can_channel, *a);
      }
      next_odom += odom_period_ns;
      if (next_odom < now) next_odom = now + odom_period_ns;  // fell behind: do not burst
    }
    const int64_t last = stats.last_frame_monotonic_ns.load();
    const int64_t silent_ms = last == 0 ? -1 : (now - last) / clock::kNsPerMs;
    const bool lidar_ok = last != 0 && silent_ms < 500;
    int8_t state = lidar_ok ? tg::heartbeat::STATE_OK : (last == 0 ? tg::heartbeat::STATE_STARTING : tg::heartbeat::STATE_DEGRADED);
    std::string detail = lidar_ok ? "" : (last == 0 ? "waiting for the first LiDAR frame" : "lidar: no frame for " + std::to_string(silent_ms) + " ms");
    if (ptp) {
      ptp->poll();
      const auto& p = ptp->status();
      heartbeat.message().ptp_port_state = timing::heartbeat_ptp_state(p);
      heartbeat.message().ptp_offset_ns = p.offset_valid ? p.offset_ns : 0;
      if (p.clock_steps > clock_steps_seen) {
        clock_steps_seen = p.clock_steps;
        last_clock_step_monotonic_ns = now;
        spdlog::warn("system clock stepped by {} ms: time stamps across the step are not comparable", p.last_step_ns / clock::kNsPerMs);
      }
      // A step is flagged for 10 s, so that whoever watches the heartbeat sees it.
      if (last_clock_step_monotonic_ns != 0 && now - last_clock_step_monotonic_ns < 10 * clock::kNsPerS) {
        if (state == tg::heartbeat::STATE_OK) state = tg::heartbeat::STATE_DEGRADED;
        detail += (detail.empty() ? "" : "; ") + std::string("system clock stepped by ") + std::to_string(p.last_step_ns / clock::kNsPerMs) + " ms";
      }
    }
    heartbeat.tick(state, detail);
    if (now >= next_status) {
      lidar::SourceCounters c;
      std::string lidar_device;
      {
        const std::lock_guard lock(stats.mutex);
        c = stats.counters;
        lidar_device = stats.device;
      }
      // Degraded: delivering, but the device sent something wrong or lost data since the last report.
      const bool new_problems = c.malformed + c.mismatched + c.lost + c.clock_steps > last_problem_count;
      last_problem_count = c.malformed + c.mismatched + c.lost + c.clock_steps;
      tg::device_status s{};
      s.timestamp_ns = clock::now_ns();
      s.head_id = cfg.head_id;
      s.kind = tg::device_status::KIND_LIDAR;
      s.driver = stats.driver;
      s.device = lidar_device;
      s.state = !lidar_ok ? tg::device_status::STATE_LOST
                : new_problems ? tg::device_status::STATE_DEGRADED
                               : tg::device_status::STATE_OK;
      s.detail = !lidar_ok ? "no frame" + (c.last_problem.empty() ? "" : "; last: " + c.last_problem)
                 : new_problems ? c.last_problem : "";
      if (c.mismatched > 0 && lidar_ok) s.detail += " (" + std::to_string(c.mismatched) + " packets mismatched)";
      s.packets = c.packets;
      s.lost = c.lost;
      s.reordered = c.reordered;
      s.malformed = c.malformed;
      s.frames = c.frames;
      s.restarts = c.restarts;
      bus.publish(channel::device(cfg.head_id), s);
      if (camera) bus.publish(channel::device(cfg.head_id), camera_status(cfg.head_id, camera->status(), camera_problems));
      if (can_odometry) bus.publish(channel::device(cfg.head_id), can_status(cfg.head_id, *can_odometry, last_odometry_monotonic_ns, can_problems));
      if (ptp) bus.publish(channel::device(cfg.head_id), ptp_status(cfg.head_id, cfg.ptp->uds_path, ptp->status(), *cfg.ptp));
      next_status = now + clock::kNsPerS;
    }
  }
  heartbeat.tick(tg::heartbeat::STATE_STOPPING, "stop requested", true);
  lidar_thread.join();
  if (camera_thread.joinable()) camera_thread.join();
  spdlog::info("head {} stopped after {} frames", cfg.head_id, stats.frames.load());
  return process::kExitOk;
}

}  // namespace

int main(int argc, char** argv) { return tg::process::run("tg-head", argc, argv, run_head); }
