// In-process risk study (issue 5): a scenario through the simulator's LiDARs (the demo heads), the
// host pipeline and the arm model, closed loop, without processes or LCM, scored by the same scorer
// as tg-eval (host/tools/eval). Fast enough for many passes: the first-warning distance distribution
// (issue 5 item 8) and tuning. Not a replacement for the scenario tests, which run the real processes.
//   tg-risk-study --scenario FILE [--host FILE] [--heads F1,F2] [--duration-s S] [--seed N]
//                 [--json FILE] [--decision-log FILE] [--reports FILE] [--quiet]
#include "tests/support/demo_heads.hpp"  // first: it includes CLI11 (see there)

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>

#include "common/process.hpp"
#include "firmware/head/head_config.hpp"
#include "firmware/sim/scenario.hpp"
#include "firmware/sim/sim_lidar.hpp"
#include "host/app/host_config.hpp"
#include "host/decision/decision_log.hpp"
#include "host/output/messages.hpp"
#include "host/pipeline/pipeline.hpp"
#include "host/tools/arm_sim/arm_model.hpp"
#include "host/tools/eval/report.hpp"
#include "host/tools/eval/scorer.hpp"
#include "host/tools/eval/truth.hpp"
#include "host/tools/eval/truth_file.hpp"

namespace {

using namespace tg;

// Every report in the track frame beside the truth of the obstacle whose geometry its centroid is
// nearest (as the scorer matches, within 0.3 m), for studying the features' errors one by one.
void write_reports(const std::string& path, const eval::SystemRun& run, const eval::TruthRecord& truth, const sim::Alignment& alignment,
                   const sim::ConstantSpeedMotion& motion) {
  std::ofstream out(path);
  size_t sample = 0;
  for (const auto& l : run.lists) {
    const double s_v = motion.chainage_at(l.timestamp_ns);
    while (sample + 1 < truth.samples.size() && truth.samples[sample].t_ns < l.timestamp_ns) ++sample;
    for (const auto& o : l.obstacles) {
      const Eigen::Vector3d c_v(o.centroid_mm[0] * 1e-3, o.centroid_mm[1] * 1e-3, o.centroid_mm[2] * 1e-3);
      const Eigen::Vector3d p = alignment.track_from_local(s_v, c_v);
      const eval::TruthObstacle* best = nullptr;
      double best_d = 0.30;
      for (const auto& [id, t] : truth.obstacles) {
        if (t.s_max_m < p.x() - 2.0 || t.s_min_m > p.x() + 2.0) continue;
        double d = INFINITY;
        for (const auto& part : t.parts) d = std::min(d, sim::signed_distance(part, p));
        if (std::max(d, 0.0) <= best_d) best_d = std::max(d, 0.0), best = &t;
      }
      nlohmann::json j{{"t_s", static_cast<double>(l.timestamp_ns - motion.epoch_ns) * 1e-9}, {"track_m", {p.x(), p.y(), p.z()}},
                       {"ahead_m", o.distance_ahead_mm * 1e-3}, {"size_m", {o.size_mm[0] * 1e-3, o.size_mm[1] * 1e-3, o.size_mm[2] * 1e-3}},
                       {"volume_m3", o.volume_cm3 * 1e-6}, {"class", o.obstacle_class}, {"points", o.points},
                       {"clearance_m", o.clearance_mm * 1e-3}, {"clearance_now_m", o.clearance_now_mm * 1e-3},
                       {"track_id", o.track_id}, {"risk", o.risk_level}};
      if (best) {
        j["id"] = best->id;
        j["true_class"] = best->obstacle_class;
        j["true_centroid_m"] = {best->centroid_m.x(), best->centroid_m.y(), best->centroid_m.z()};
        j["true_size_m"] = {best->size_m.x(), best->size_m.y(), best->size_m.z()};
        j["true_volume_m3"] = best->volume_m3;
        j["compact"] = best->compact;
        if (sample < truth.samples.size())
          for (const auto& st : truth.samples[sample].obstacles)
            if (st.id == best->id && st.in_zone) {
              j["true_clearance_m"] = st.clearance_zone_m;
              j["true_clearance_now_m"] = st.clearance_zone_now_m;
            }
      }
      out << j.dump() << "\n";
    }
  }
}

}  // namespace

int run_study(int argc, char** argv) {
  CLI::App app{"tg-risk-study: a scenario through sim LiDARs + host pipeline + arm model, in process, scored"};
  std::string scenario_path, host_path = std::string(TG_SOURCE_DIR) + "/deploy/config/demo/host.yaml";
  std::vector<std::string> head_ids{"F1", "F2"};
  std::string json_path, decision_log_path, reports_path;
  double duration_s = 0;
  uint64_t seed = 0;
  bool quiet = false, open_loop = false, print_arm = false;
  double probe_chainage = NAN, probe_y = 0, probe_z = 0;
  app.add_option("--scenario", scenario_path, "scenario file")->required();
  app.add_option("--host", host_path, "host configuration (default: the demo's)");
  test::add_heads_option(app, head_ids);
  app.add_option("--duration-s", duration_s, "simulated seconds (default: until the train leaves the tunnel, or 5 s after it comes to rest for good)");
  app.add_option("--seed", seed, "added to every LiDAR's noise seed (another draw of the same world)");
  app.add_option("--json", json_path, "write the score as JSON");
  app.add_option("--decision-log", decision_log_path, "write the decision log (JSON lines)");
  app.add_option("--reports", reports_path,
                 "write every report with the truth of the obstacle whose geometry its centroid is nearest (JSON lines; feature errors)");
  app.add_flag("--open-loop", open_loop, "the arm stays at the working position (clearances as if not avoided)");
  app.add_flag("--quiet", quiet, "print only the requirement table");
  app.add_flag("--print-arm", print_arm, "print the true clearance of every obstacle alongside the arm, per cycle");
  app.add_option("--probe", probe_chainage, "print the watched points near this chainage every cycle (debugging)");
  app.add_option("--probe-y", probe_y, "... near this lateral position (track y)");
  app.add_option("--probe-z", probe_z, "... and height");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? process::kExitOk : process::kExitConfig;
  }
  if (const auto problem = test::demo_heads_problem(head_ids)) {
    std::fprintf(stderr, "tg-risk-study: %s\n", problem->c_str());
    return process::kExitConfig;
  }

  sim::Scenario scenario = sim::load_scenario(scenario_path);
  sim::ConstantSpeedMotion motion = scenario.motion;
  motion.epoch_ns = 1'000'000'000'000LL;
  motion.time_scale = 1.0;
  const sim::TunnelWorld world(scenario.world_config());
  host::HostConfig host = host::load_host_config(host_path);
  host.pipeline.head_end.clear();
  std::vector<std::unique_ptr<sim::SimLidar>> lidars;
  std::vector<Eigen::Isometry3d> mounts;
  for (const auto& id : head_ids) {
    head::HeadConfig hc = head::load_head_config(std::string(TG_SOURCE_DIR) + "/deploy/config/demo/head-" + id + ".yaml");
    hc.lidar.sim.seed += seed;
    lidars.push_back(std::make_unique<sim::SimLidar>(world, hc.lidar.sim, hc.lidar.vehicle_from_lidar, motion));
    mounts.push_back(hc.lidar.vehicle_from_lidar);
    host.pipeline.head_end[id] = id[0] == 'F' ? 1 : -1;
  }
  host.pipeline.track_curvature_per_m = world.alignment().curvature_per_m();
  pipeline::Pipeline pipe(host.pipeline);
  armsim::ArmModel arm(armsim::ArmModelConfig{});
  eval::TruthModel truth_model(world, motion, host.pipeline.envelope);
  std::unique_ptr<decision::DecisionLog> dlog;
  if (!decision_log_path.empty()) {
    std::remove(decision_log_path.c_str());
    dlog = std::make_unique<decision::DecisionLog>(decision_log_path);
  }

  eval::TruthRecord truth;
  truth.header = eval::make_header(truth_model, scenario.name, 10);
  eval::SystemRun run;

  const double length_m = scenario.length_m;
  int64_t frames = 0;
  // The pipeline's cycles (sensor simulation not counted): the longest, and how many overran the
  // 10 Hz frame period (in the host a late cycle delays the command and the next frames wait).
  constexpr double kCycleBudget_ms = 100.0;
  double longest_ms = 0;
  int64_t over_budget = 0;
  // Where the longest cycle was, and what it held: a slow cycle is found by its load, not searched for.
  std::string longest_at;
  uint16_t sequence = 0;
  std::array<int32_t, 4> reported{};
  // A train that comes to rest for good never leaves the tunnel: without --duration-s the run looks at
  // it standing for this long and stops.
  constexpr int64_t kRestLook_ns = 5'000'000'000;
  const std::optional<int64_t> rests_from_ns = motion.rests_from_ns();
  bool interrupted = false;  // the score is then of the part that ran, and the exit status says so
  for (int64_t n = 0;; ++n) {
    const int64_t start_ns = lidars.front()->frame_start_ns(n);
    const int64_t end_ns = start_ns + 100'000'000;
    if (duration_s > 0 && end_ns > motion.epoch_ns + static_cast<int64_t>(duration_s * 1e9)) break;
    const double t_s = static_cast<double>(end_ns - motion.epoch_ns) * 1e-9;
    if (process::stop_requested()) {
      std::fprintf(stderr, "tg-risk-study: interrupted at %.1f s simulated; scoring the run so far\n", t_s);
      interrupted = true;
      break;
    }
    if (duration_s <= 0 && rests_from_ns && end_ns > *rests_from_ns + kRestLook_ns) {
      std::fprintf(stderr, "tg-risk-study: the train stands still for good from %.1f s simulated; scored up to %.1f s (--duration-s to look longer)\n",
                   static_cast<double>(*rests_from_ns - motion.epoch_ns) * 1e-9, t_s);
      break;
    }
    // The train leaves the tunnel: forward, once the zone would reach beyond its far end; in reverse,
    // once past its start (a reverse run may start within 25 m of the far end).
    const double s_now = motion.chainage_at(end_ns);
    // The direction of travel (the scenario's while standing still): also the truth's below.
    const int moving_dir = motion.direction_at(end_ns);
    const int dir = moving_dir != 0 ? moving_dir : motion.direction;
    if ((dir >= 0 && s_now > length_m - 25) || s_now < -5) break;
    // The arm: the controller follows the last command at its rate; the host reads its position.
    arm.step(end_ns);
    const auto rep = arm.report();
    for (size_t a = 0; a < 4; ++a) reported[a] = open_loop ? 0 : rep.retraction_mm[a];
    std::vector<ingest::AssembledFrame> assembled(lidars.size());
    pipeline::CycleInput in;
    for (size_t k = 0; k < lidars.size(); ++k) {
      const lidar::LidarFrame f = lidars[k]->frame(n);
      auto& a = assembled[k];
      a.head_id = head_ids[k];
      a.frame_id = n;
      a.start_ns = f.start_ns;
      a.duration_ns = f.duration_ns;
      a.vehicle_from_lidar = mounts[k];
      a.points.reserve(f.points.size());
      for (const auto& p : f.points) a.points.push_back({Eigen::Vector3f(p.x_m, p.y_m, p.z_m), p.time_offset_ns, p.reflectivity, p.tag});
      in.frames.push_back(&a);
    }
    in.time_ns = end_ns;
    in.motion = {true, s_now, std::abs(motion.velocity_at(end_ns)), motion.direction_at(end_ns)};
    in.retraction_mm = reported;
    in.track_curvature_per_m = world.alignment().curvature_per_m();
    const auto process_start = std::chrono::steady_clock::now();
    const pipeline::CycleOutput out = pipe.process(in);
    const double process_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - process_start).count();
    ++frames;
    auto load = [&] {
      char text[200];
      std::snprintf(text, sizeof text, "t %.1f s, chainage %.2f m: %ld zone points, %ld candidates, %d clusters, %zu obstacles", t_s,
                    s_now, static_cast<long>(out.sweep.watched), static_cast<long>(out.candidate_points), out.clusters,
                    out.obstacles.size());
      return std::string(text);
    };
    if (process_ms > longest_ms) longest_ms = process_ms, longest_at = load();
    if (process_ms > kCycleBudget_ms) {
      ++over_budget;
      if (!quiet) std::fprintf(stderr, "cycle over %.0f ms: %.1f ms at %s\n", kCycleBudget_ms, process_ms, load().c_str());
    }
    if (std::isfinite(probe_chainage) && std::abs(probe_chainage - s_now) < 22) {
      // The same detection again, to look at its intermediate points near the probe.
      static envelope::SweptEnvelope probe_env(host.pipeline.envelope);
      static pipeline::DetectionWorkspace ws;
      const auto d = pipeline::detect_obstacles(pipe.dense_map(), probe_env, {out.direction, out.curvature_per_m}, s_now,
                                                host.pipeline.detection, ws);
      std::vector<int> cand_of(ws.zone.size(), -1);
      for (size_t c = 0; c < d.filter.candidates.size(); ++c) cand_of[d.filter.candidates[c].zone_index] = static_cast<int>(c);
      for (const auto& o : d.obstacles) {
        if (std::abs(o.chainage_m - probe_chainage) > 0.5 || std::hypot(o.lateral_m - probe_y, o.vertical_m - probe_z) > 0.3) continue;
        std::printf("   obstacle: chainage %+.3f y %.3f z %.3f points %d class %d clearance %.3f height %.3f\n", o.chainage_m - probe_chainage,
                    o.lateral_m, o.vertical_m, o.points, o.obstacle_class, o.clearance_m, o.height_m);
      }
      int shown = 0;
      size_t zone_evidence = 0;
      for (const auto& z : ws.zone) zone_evidence += z.frame_slot == densify::kEvidenceSlot ? 1 : 0;
      std::printf("probe cycle %ld: %.2f m ahead (%zu zone points, %zu evidence)\n", static_cast<long>(n), probe_chainage - s_now - 0.75,
                  ws.zone.size(), zone_evidence);
      for (size_t i = 0; i < ws.zone.size(); ++i) {
        const auto& z = ws.zone[i];
        if (std::abs(z.s_m + s_now - probe_chainage) > 0.3 || std::hypot(z.y_m - probe_y, z.z_m - probe_z) > 0.15) continue;
        if (z.clearance_m > 0.09 && cand_of[i] < 0) continue;
        const int c = cand_of[i];
        std::printf("   s %+.3f y %.3f z %.3f slot %d clr %.3f %s", z.s_m + s_now - probe_chainage, z.y_m, z.z_m, z.frame_slot, z.clearance_m,
                    c >= 0 ? "CAND" : "");
        if (c >= 0) std::printf(" lining %.3f sigma %.4f proud %.3f%s", d.filter.candidates[c].lining_clearance_m,
                                d.filter.candidates[c].lining_sigma_m, d.filter.candidates[c].proud_m,
                                d.filter.candidates[c].seed ? " seed" : "");
        std::printf("\n");
        if (++shown > 400) break;
      }
    }
    const uint16_t reasons = out.problem.empty() ? 0 : modbus_map::kReasonBadInput;
    auto cmd = output::to_host_command(out, ++sequence, reasons);
    cmd.heartbeat = static_cast<uint16_t>(n);
    arm.command(cmd, end_ns);
    run.lists.push_back(output::to_obstacle_list(out, n));
    run.risks.push_back(output::to_risk_decision(out, n));
    if (dlog) dlog->write({end_ns, n, out.problem.empty() ? "ok" : out.problem, in.motion, out.curvature_per_m, reported,
                           out.map_points, out.margin_m, &out.obstacles, &out.command});
    // Truth at the cycle's time, with the arm as it is.
    std::vector<const eval::TruthObstacle*> fresh;
    truth_model.obstacles_near(s_now - 20.0, s_now + 30.0, &fresh);
    for (const auto* o : fresh) truth.obstacles[o->id] = *o;
    truth.samples.push_back(truth_model.sample(end_ns, reported, true, dir));
    if (print_arm) {
      // As the arm is, and as it would be once at the command (a pose that only the moving collides in
      // is told apart from one that collides where it ends).
      const auto& commanded = out.command.retraction_mm;
      const eval::TruthSample at_command = truth_model.sample(end_ns, commanded, true, dir);
      for (size_t k = 0; k < truth.samples.back().obstacles.size(); ++k) {
        const auto& o = truth.samples.back().obstacles[k];
        if (!o.at_arm) continue;
        std::printf("arm at %.2f (retraction %d %d %d %d): obstacle %d clearance %+.0f mm (actuator %d); at the command %d %d %d %d: %+.0f mm\n",
                    s_now, reported[0], reported[1], reported[2], reported[3], o.id, o.clearance_arm_m * 1e3, o.actuator, commanded[0],
                    commanded[1], commanded[2], commanded[3], at_command.obstacles[k].clearance_arm_m * 1e3);
      }
    }
    if (!quiet && n % 50 == 0) {
      std::fprintf(stderr, "t %5.1f s  chainage %7.2f  map %6d  zone %6ld  candidates %4ld  obstacles %3zu  cycle %6.1f ms  retraction %d %d %d %d  %s\n",
                   t_s, s_now, out.map_points, static_cast<long>(out.sweep.watched),
                   static_cast<long>(out.candidate_points), out.obstacles.size(), process_ms, out.command.retraction_mm[0],
                   out.command.retraction_mm[1], out.command.retraction_mm[2], out.command.retraction_mm[3], out.problem.c_str());
    }
  }
  if (frames == 0) {
    // A table of n/a would read as a run with nothing to report.
    char why[256];
    std::snprintf(why, sizeof why,
                  "no frame simulated: the train starts at chainage %.1f m of a %.1f m tunnel (a forward run stops 25 m before "
                  "its end, any run 5 m before its start), or --duration-s is below one frame (0.1 s)",
                  motion.chainage_at(motion.epoch_ns), length_m);
    throw std::runtime_error(why);
  }
  truth.ended = true;
  const eval::Score score = eval::score(truth, run);
  std::printf("%s", eval::table_text(score).c_str());
  if (!quiet) {
    for (const auto& o : score.obstacles) {
      std::printf("  obstacle %3d %-20s width %5.1f mm  protrusion %5.1f mm  clearance %+6.1f mm  det %d warn %d  first det %5.1f m  "
                  "first warn %5.1f m  pos %5.1f mm  vol %+6.1f %%  clr %+5.1f mm  class %.2f  arm %+6.1f mm\n",
                  o.id, o.kind.c_str(), o.width_m * 1e3, o.protrusion_m * 1e3, o.clearance_working_m * 1e3, o.detected, o.warned,
                  o.first_detection_m, o.first_warning_m, o.position_error_m * 1e3, o.volume_error * 100, o.clearance_error_m * 1e3,
                  o.class_accuracy, o.min_clearance_arm_m * 1e3);
    }
    for (const auto& f : score.false_detections)
      std::printf("  false detection at chainage %.2f, t %.1f s, %d reports, max risk %d\n", f.chainage_m, f.t_s, f.reports, f.max_risk);
  }
  if (!json_path.empty()) std::ofstream(json_path) << eval::to_json(score).dump(2) << "\n";
  if (!reports_path.empty()) write_reports(reports_path, run, truth, world.alignment(), motion);
  std::fprintf(stderr, "%ld frames; pipeline cycles: longest %.1f ms (%s), %ld over %.0f ms\n", static_cast<long>(frames), longest_ms,
               longest_at.c_str(), static_cast<long>(over_budget), kCycleBudget_ms);
  return interrupted ? process::kExitFailure : process::kExitOk;
}

int main(int argc, char** argv) { return tg::process::run("tg-risk-study", argc, argv, run_study); }
