// tg-host: the host pipeline. Subscribes to the heads, runs the pipeline on every assembled LiDAR
// frame, publishes TG_OBSTACLES / TG_RISK / TG_ARM_STATE, and commands the arm controller over
// Modbus-TCP, falling back to the fail-safe command whenever its inputs cannot be trusted.
#include <spdlog/spdlog.h>
#include <tg/arm_state.hpp>
#include <tg/device_status.hpp>
#include <tg/heartbeat.hpp>
#include <tg/lidar_chunk.hpp>
#include <tg/odometry.hpp>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <map>
#include <memory>

#include "common/bus.hpp"
#include "common/clock.hpp"
#include "common/heartbeat.hpp"
#include "common/process.hpp"
#include "host/app/age_histogram.hpp"
#include "host/app/host_config.hpp"
#include "host/decision/decision_log.hpp"
#include "host/ego_motion/ego_motion_message.hpp"
#include "host/ingest/frame_assembler.hpp"
#include "host/ingest/instant_queue.hpp"
#include "host/ingest/odometry_buffer.hpp"
#include "host/output/messages.hpp"
#include "host/output/modbus_link.hpp"
#include "host/pipeline/pipeline.hpp"
#include "host/safety/failsafe_monitor.hpp"
#include "proto/channels.hpp"

namespace {

using namespace tg;

struct Summary {
  int64_t cycles = 0;                    // cycles that decided (risk detection, command)
  int64_t cycles_caught_up = 0;          // older instants of a backlog: registered and densified only
  int64_t cycles_with_obstacles = 0;
  int64_t obstacles_reported = 0;
  int64_t warnings = 0;                  // cycles with risk >= WARNING
  int64_t unknown_head_chunks = 0;
  int64_t odometry_rejected = 0;
  int64_t failsafe_episodes = 0;
  std::map<std::string, int64_t> failsafe_reasons;  // each cause (safety::failsafe_causes), counted when it began
  std::map<std::string, int64_t> ego_status;        // cycles per ego-motion status
  int32_t max_retraction_mm[4] = {0, 0, 0, 0};
  int64_t bad_input_cycles = 0;                     // arm state out of range, dense map with NaNs
  int64_t max_track_id = 0;                         // obstacles tracked over the run
};

int run_host(int argc, char** argv) {
  CLI::App app{"tg-host: obstacle detection pipeline and arm command"};
  std::string config_path, summary_path;
  bool check_only = false;
  app.add_option("--config", config_path, "host configuration file (YAML)")->required();
  app.add_option("--summary-json", summary_path, "write the run summary as JSON to this file at exit");
  app.add_flag("--check-config", check_only, "validate the configuration and exit");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? process::kExitOk : process::kExitConfig;
  }
  const host::HostConfig cfg = host::load_host_config(config_path);
  spdlog::set_level(spdlog::level::from_str(cfg.log_level));
  if (check_only) {
    spdlog::info("configuration {} is valid", config_path);
    return process::kExitOk;
  }

  Bus bus(cfg.lcm_url);
  ingest::FrameAssembler assembler(cfg.assembler);
  ingest::OdometryBuffer odometry;
  pipeline::Pipeline pipe(cfg.pipeline);
  std::vector<std::string> head_ids;
  for (const auto& h : cfg.heads) head_ids.push_back(h.id);
  safety::FailsafeMonitor monitor(cfg.safety, head_ids, clock::monotonic_ns());
  std::unique_ptr<output::ModbusLink> link;
  if (cfg.modbus_enabled) {
    link = std::make_unique<output::ModbusLink>(cfg.modbus);
    link->start();
  }
  Summary summary;
  std::unique_ptr<decision::DecisionLog> decision_log;
  if (!cfg.pipeline.decision.log_path.empty()) decision_log = std::make_unique<decision::DecisionLog>(cfg.pipeline.decision.log_path);
  std::map<std::string, ingest::AssembledFrame> latest;
  ingest::InstantQueue instants_queue(head_ids, cfg.instants);
  // Frames' age when assembled, and commands' age (from their frame's end) when handed to the link.
  app::AgeHistogram frame_age, command_age;
  auto queue_frame = [&](ingest::AssembledFrame f, int64_t now) {
    frame_age.add(clock::now_ns() - (f.start_ns + f.duration_ns));
    instants_queue.push(std::move(f), now);
  };

  bus.subscribe<tg::lidar_chunk>(channel::kLidarPattern, [&](const std::string&, const tg::lidar_chunk& c, int64_t now) {
    if (!cfg.pipeline.head_end.count(c.head_id)) {
      if (summary.unknown_head_chunks++ == 0) spdlog::warn("ignoring chunks of head '{}', which is not configured", c.head_id);
      return;
    }
    monitor.heard_head(c.head_id, now);
    std::string why;
    for (auto& f : assembler.add(c, now, &why)) queue_frame(std::move(f), now);
    if (!why.empty()) spdlog::debug("chunk of head {} dropped: {}", c.head_id, why);
  });
  bus.subscribe<tg::odometry>(channel::kOdometry, [&](const std::string&, const tg::odometry& m, int64_t now) {
    if (odometry.add(m)) {
      monitor.heard_odometry(now);
    } else if (summary.odometry_rejected++ == 0) {
      spdlog::warn("odometry sample rejected (invalid, non-finite or out of time order)");
    }
  });

  HeartbeatPublisher heartbeat(bus, "tg-host", "HOST", "");
  uint16_t sequence = 0;
  int64_t cycle = 0;
  safety::Verdict verdict = monitor.evaluate(clock::monotonic_ns());
  bool was_failsafe = false;
  std::vector<std::string> failsafe_causes_now;  // safety::failsafe_causes of the fail-safe in force
  pipeline::CycleOutput last_cycle;
  std::array<int32_t, 4> last_logged_retraction{};
  int64_t next_arm_publish = 0, next_status = 0;
  spdlog::info("host: {} head(s), Modbus {}", head_ids.size(),
               cfg.modbus_enabled ? cfg.modbus.host + ":" + std::to_string(cfg.modbus.port) : std::string("disabled"));

  // Every cycle's ego-motion, decided or caught up: published, counted, a new status said once.
  auto report_ego = [&](const pipeline::CycleOutput& out, double process_ms) {
    bus.publish(channel::kEgoMotion, ego::to_message(out.ego, cycle, static_cast<int>(pipe.dense_map().size()),
                                                     out.map_frames, process_ms));
    const auto& e = out.ego;
    if (e.status == ego::Status::kRegistrationFailed) {
      spdlog::debug("ego-motion: registration distrusted: {} of {} points inliers, score {:.3f} m, correction {:.3f} m, "
                    "{} iterations", static_cast<int>(e.inlier_fraction * e.keypoints), e.keypoints, e.score_m, e.correction_m,
                    e.iterations);
    }
    if (++summary.ego_status[std::string(ego::to_string(e.status))] == 1 && e.status != ego::Status::kOk &&
        e.status != ego::Status::kInitialised) {
      spdlog::warn("ego-motion: {} (first time)", ego::to_string(e.status));
    }
  };
  while (!process::stop_requested()) {
    if (bus.handle(10) < 0 && !process::stop_requested()) {
      spdlog::error("LCM receive failed; retrying");
      process::sleep_ms(100);
    }
    const int64_t now = clock::monotonic_ns();
    for (auto& f : assembler.flush(now)) queue_frame(std::move(f), now);

    std::array<int32_t, 4> retraction{};
    if (link) {
      if (auto arm = link->arm()) {
        monitor.heard_arm(arm->read_monotonic_ns, arm->heartbeat_changed_monotonic_ns);
        for (int a = 0; a < 4; ++a) retraction[static_cast<size_t>(a)] = arm->report.retraction_mm[static_cast<size_t>(a)];
      }
    }
    verdict = monitor.evaluate(now);

    // One cycle per instant (ingest/instant_queue.hpp): the newest waits briefly for every live head's
    // frame of it; the older instants of a backlog come at once.
    auto instants = instants_queue.pop_ready(now);
    for (size_t k = 0; k < instants.size() && !process::stop_requested(); ++k) {
      std::string id;
      for (auto& f : instants[k]) {
        id = f.head_id;
        latest[id] = std::move(f);
      }
      const auto& trigger = latest[id];  // the group's newest frame
      pipeline::CycleInput in;
      in.time_ns = trigger.start_ns + trigger.duration_ns;
      // A backlog's older instants are registered and densified only; the newest is decided on.
      in.detect = k + 1 == instants.size();
      for (const auto& [hid, frame] : latest) {
        const int64_t age = in.time_ns - (frame.start_ns + frame.duration_ns);
        if (age >= 0 && age <= cfg.frame_pairing_ms * clock::kNsPerMs) in.frames.push_back(&frame);
      }
      in.motion = odometry.at(in.time_ns);
      in.retraction_mm = retraction;
      const int64_t process_start_ns = clock::monotonic_ns();
      pipeline::CycleOutput out = pipe.process(in);
      const double process_ms = static_cast<double>(clock::monotonic_ns() - process_start_ns) * 1e-6;
      if (!in.detect) {
        ++cycle;
        ++summary.cycles_caught_up;
        report_ego(out, process_ms);
        continue;
      }
      last_cycle = std::move(out);
      // Input the pipeline could not trust: no guess, the fail-safe (held for a head timeout).
      if (!last_cycle.problem.empty()) {
        if (summary.bad_input_cycles++ == 0) spdlog::warn("bad input: {} (first time)", last_cycle.problem);
        monitor.bad_input(last_cycle.problem, now);
        verdict = monitor.evaluate(now);
      }
      ++cycle;
      ++summary.cycles;
      if (!last_cycle.obstacles.empty()) ++summary.cycles_with_obstacles;
      summary.obstacles_reported += static_cast<int64_t>(last_cycle.obstacles.size());
      if (last_cycle.command.risk_level >= 2) ++summary.warnings;
      for (int a = 0; a < 4; ++a) {
        summary.max_retraction_mm[a] = std::max(summary.max_retraction_mm[a], last_cycle.command.retraction_mm[static_cast<size_t>(a)]);
      }
      bus.publish(channel::kObstacles, output::to_obstacle_list(last_cycle, cycle));
      report_ego(last_cycle, process_ms);
      auto risk = output::to_risk_decision(last_cycle, cycle);
      risk.failsafe = verdict.failsafe();
      risk.failsafe_reason = verdict.text;
      bus.publish(channel::kRisk, risk);
      // A command is as old as the frame it was made from: a host that falls behind (frames queued
      // while it processes) must not pass its late commands off as fresh; the link replaces a command
      // older than its limit by the fail-safe. (Aged from `now`, read before processing, it missed the
      // queueing, and on a loaded machine the arm was commanded seconds late.)
      const int64_t data_age_ns = std::max<int64_t>(0, clock::now_ns() - in.time_ns);
      command_age.add(data_age_ns);
      if (link) link->set_command(output::to_host_command(last_cycle, ++sequence, verdict.reasons), clock::monotonic_ns() - data_age_ns);
      for (const auto& o : last_cycle.obstacles) summary.max_track_id = std::max<int64_t>(summary.max_track_id, o.track_id);
      if (decision_log) {
        decision_log->write({in.time_ns, cycle, verdict.failsafe() ? "failsafe: " + verdict.text : std::string("ok"), in.motion,
                             last_cycle.curvature_per_m, in.retraction_mm, last_cycle.map_points, last_cycle.margin_m,
                             &last_cycle.obstacles, &last_cycle.command});
      }
      // Every change of the command goes into the log with what caused it.
      if (last_cycle.command.retraction_mm != last_logged_retraction) {
        const auto& r = last_cycle.command.retraction_mm;
        spdlog::info("command: retraction arm {} / antennas {} {} {} mm{}{}", r[0], r[1], r[2], r[3],
                     last_cycle.command.reason.empty() ? "" : " -- ", last_cycle.command.reason);
        last_logged_retraction = r;
      }
    }

    // The fail-safe does not wait for a frame: a silent head produces none.
    // Each cause is counted and logged when it begins, also within an episode: a run that started in
    // the fail-safe ("waiting for head F1") and stayed in it for another cause ("no view ahead of end
    // B") must say so, not only what opened the episode.
    auto causes = verdict.failsafe() ? safety::failsafe_causes(verdict.text) : std::vector<std::string>{};
    bool new_cause = false;
    for (const auto& c : causes) {
      if (std::find(failsafe_causes_now.begin(), failsafe_causes_now.end(), c) != failsafe_causes_now.end()) continue;
      ++summary.failsafe_reasons[c];
      new_cause = true;
    }
    if (new_cause && was_failsafe) spdlog::warn("FAIL-SAFE continues: {}", verdict.text);
    failsafe_causes_now = std::move(causes);
    if (verdict.failsafe() != was_failsafe) {
      if (verdict.failsafe()) {
        ++summary.failsafe_episodes;
        spdlog::warn("FAIL-SAFE: {}", verdict.text);
      } else {
        spdlog::info("fail-safe cleared");
      }
      was_failsafe = verdict.failsafe();
      if (link) link->set_command(output::to_host_command(last_cycle, ++sequence, verdict.reasons), clock::monotonic_ns());
      auto risk = output::to_risk_decision(last_cycle, cycle);
      risk.failsafe = verdict.failsafe();
      risk.failsafe_reason = verdict.text;
      bus.publish(channel::kRisk, risk);
    } else if (verdict.failsafe() && link) {
      // Keep the command fresh so that the link does not flag the pipeline as stalled.
      link->set_command(output::to_host_command(last_cycle, sequence, verdict.reasons), clock::monotonic_ns());
    }

    if (now >= next_arm_publish && link) {
      next_arm_publish = now - next_arm_publish > 200 * clock::kNsPerMs ? now + 100 * clock::kNsPerMs
                                                                         : next_arm_publish + 100 * clock::kNsPerMs;
      tg::arm_state s{};
      s.timestamp_ns = clock::now_ns();
      const auto arm = link->arm();
      const auto st = link->status();
      s.link_ok = st.connected && arm.has_value();
      s.controller_state = arm ? static_cast<int8_t>(arm->report.controller_state) : tg::arm_state::CONTROLLER_UNKNOWN;
      for (int a = 0; a < 4; ++a) {
        s.retraction_mm[a] = arm ? arm->report.retraction_mm[static_cast<size_t>(a)] : 0;
        s.target_retraction_mm[a] = arm ? arm->report.target_mm[static_cast<size_t>(a)] : 0;
      }
      s.acknowledged_sequence = arm ? arm->report.acknowledged_sequence : 0;
      s.controller_heartbeat = arm ? arm->report.heartbeat : 0;
      bus.publish(channel::kArmState, s);
    }
    if (now >= next_status) {
      next_status = now + clock::kNsPerS;
      if (link) {
        const auto st = link->status();
        tg::device_status d{};
        d.timestamp_ns = clock::now_ns();
        d.head_id = "host";
        d.kind = tg::device_status::KIND_ARM_LINK;
        d.driver = "modbus-tcp";
        d.device = cfg.modbus.host + ":" + std::to_string(cfg.modbus.port);
        d.state = st.connected ? tg::device_status::STATE_OK : tg::device_status::STATE_LOST;
        d.detail = st.connected ? "" : st.last_error;
        d.packets = st.writes + st.reads;
        d.lost = st.errors;
        d.frames = st.writes;
        d.restarts = st.connects;
        bus.publish(channel::device("HOST"), d);
      }
    }
    heartbeat.tick(verdict.failsafe() ? tg::heartbeat::STATE_DEGRADED : tg::heartbeat::STATE_OK, verdict.text);
  }
  heartbeat.tick(tg::heartbeat::STATE_STOPPING, "stop requested", true);
  if (link) link->stop();

  // The run summary: what the operator and the tests read.
  const auto& a = assembler.counters();
  const auto st = link ? link->status() : output::LinkStatus{};
  spdlog::info("summary: frames {} complete, {} incomplete ({} chunks missing, {} duplicate, {} late, {} malformed)",
               a.frames_complete, a.frames_incomplete, a.chunks_missing, a.chunks_duplicate, a.chunks_late,
               a.chunks_malformed);
  spdlog::info("summary: {} cycles ({} more instants of a backlog registered only; {} instants with every live head, "
               "{} released after waiting {} ms for one), {} with obstacles, {} obstacle reports, {} cycles at warning or "
               "above",
               summary.cycles, summary.cycles_caught_up, instants_queue.instants_complete(), instants_queue.instants_timed_out(),
               cfg.instants.wait_ns / clock::kNsPerMs, summary.cycles_with_obstacles, summary.obstacles_reported, summary.warnings);
  spdlog::info("summary: max retraction arm {} / antennas {} {} {} mm", summary.max_retraction_mm[0],
               summary.max_retraction_mm[1], summary.max_retraction_mm[2], summary.max_retraction_mm[3]);
  spdlog::info("summary: Modbus {} writes ({} fail-safe), {} reads, {} errors, {} connects; {} fail-safe episodes",
               st.writes, st.failsafe_writes, st.reads, st.errors, st.connects, summary.failsafe_episodes);
  spdlog::info("summary: frame age on arrival median {} / p90 {} / max {} ms; command age median {} / p90 {} / max {} ms, "
               "{} of {} older than {} ms",
               frame_age.quantile_ms(0.5), frame_age.quantile_ms(0.9), frame_age.max_ms(), command_age.quantile_ms(0.5),
               command_age.quantile_ms(0.9), command_age.max_ms(), command_age.older_than_ms(cfg.modbus.command_max_age_ms),
               command_age.count(), cfg.modbus.command_max_age_ms);
  spdlog::info("summary: {} malformed LCM messages, {} chunks of unknown heads, {} odometry samples rejected",
               bus.malformed_total(), summary.unknown_head_chunks, summary.odometry_rejected);
  if (!summary_path.empty()) {
    nlohmann::json j;
    j["frames_complete"] = a.frames_complete;
    j["frames_incomplete"] = a.frames_incomplete;
    j["chunks_missing"] = a.chunks_missing;
    j["chunks_duplicate"] = a.chunks_duplicate;
    j["chunks_late"] = a.chunks_late;
    j["chunks_malformed"] = a.chunks_malformed;
    j["head_restarts"] = a.head_restarts;
    j["cycles"] = summary.cycles;
    j["cycles_caught_up"] = summary.cycles_caught_up;
    j["instants_complete"] = instants_queue.instants_complete();
    j["instants_timed_out"] = instants_queue.instants_timed_out();
    j["cycles_with_obstacles"] = summary.cycles_with_obstacles;
    j["obstacle_reports"] = summary.obstacles_reported;
    j["warning_cycles"] = summary.warnings;
    j["max_retraction_mm"] = summary.max_retraction_mm;
    j["modbus"] = {{"writes", st.writes}, {"failsafe_writes", st.failsafe_writes}, {"reads", st.reads},
                   {"errors", st.errors}, {"connects", st.connects}, {"pipeline_stale", st.pipeline_stale}};
    auto ages = [](const app::AgeHistogram& h) {
      return nlohmann::json{{"count", h.count()}, {"median_ms", h.quantile_ms(0.5)}, {"p90_ms", h.quantile_ms(0.9)},
                            {"max_ms", h.max_ms()}};
    };
    j["frame_age_on_arrival"] = ages(frame_age);
    j["command_age"] = ages(command_age);
    j["command_age"]["over_limit"] = command_age.older_than_ms(cfg.modbus.command_max_age_ms);
    j["failsafe_episodes"] = summary.failsafe_episodes;
    j["failsafe_reasons"] = summary.failsafe_reasons;
    j["ego_motion_status"] = summary.ego_status;
    j["bad_input_cycles"] = summary.bad_input_cycles;
    j["obstacle_tracks"] = summary.max_track_id;
    j["decision_log_lines"] = decision_log ? decision_log->lines() : 0;
    j["lcm_malformed"] = bus.malformed_total();
    j["unknown_head_chunks"] = summary.unknown_head_chunks;
    j["odometry_rejected"] = summary.odometry_rejected;
    std::ofstream(summary_path) << j.dump(2) << "\n";
  }
  return process::kExitOk;
}

}  // namespace

int main(int argc, char** argv) { return tg::process::run("tg-host", argc, argv, run_host); }
