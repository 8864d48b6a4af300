// tg-sim-truth: the ground truth of a simulated run, live. Knows the scenario and the run's epoch
// (like every simulated head), follows the train, poses the arm + antenna envelope as TG_ARM_STATE
// reports it, and publishes TG_SIM_TRUTH at a fixed simulated rate; writes the same, with every
// obstacle's exact geometry, to a JSON-lines file for tg-eval.
//
//   tg-sim-truth --scenario S.yaml --host-config host.yaml --sim-epoch-ns N --out truth.jsonl
#include <spdlog/spdlog.h>
#include <tg/arm_state.hpp>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <deque>
#include <fstream>

#include "common/bus.hpp"
#include "common/clock.hpp"
#include "common/config.hpp"
#include "common/process.hpp"
#include "firmware/sim/scenario.hpp"
#include "host/tools/eval/truth_file.hpp"
#include "proto/channels.hpp"

namespace {

using namespace tg;

struct ArmSample {
  int64_t t_ns;  // simulated time
  std::array<int32_t, 4> retraction_mm;
};

// The arm's retraction at simulated time t, linear between the reports around it.
std::array<int32_t, 4> retraction_at(const std::deque<ArmSample>& arm, int64_t t) {
  if (arm.empty()) return {};
  if (t <= arm.front().t_ns) return arm.front().retraction_mm;
  if (t >= arm.back().t_ns) return arm.back().retraction_mm;
  auto it = std::lower_bound(arm.begin(), arm.end(), t, [](const ArmSample& a, int64_t x) { return a.t_ns < x; });
  const ArmSample& b = *it;
  const ArmSample& a = *(it - 1);
  const double f = static_cast<double>(t - a.t_ns) / static_cast<double>(std::max<int64_t>(1, b.t_ns - a.t_ns));
  std::array<int32_t, 4> r{};
  for (size_t i = 0; i < 4; ++i) r[i] = static_cast<int32_t>(std::lround(a.retraction_mm[i] + f * (b.retraction_mm[i] - a.retraction_mm[i])));
  return r;
}

int run_truth(int argc, char** argv) {
  CLI::App app{"tg-sim-truth: ground truth of a simulated run, on TG_SIM_TRUTH and in a file"};
  std::string scenario_path, host_path, out_path, lcm_url;
  int64_t epoch_ns = 0;
  double rate_hz = 20, duration_s = 0;
  int delay_ms = 250;
  bool check_only = false;
  app.add_option("--scenario", scenario_path, "scenario file (YAML), as the heads use")->required();
  app.add_option("--host-config", host_path, "tg-host configuration: its envelope (and lcm_url) are used")->required();
  app.add_option("--sim-epoch-ns", epoch_ns, "the run's epoch, as given to every tg-head (default: now)");
  app.add_option("--out", out_path, "truth file to write (JSON lines)")->required();
  app.add_option("--rate-hz", rate_hz, "truth samples per simulated second")->check(CLI::Range(1.0, 200.0));
  app.add_option("--duration-s", duration_s, "stop after this many simulated seconds from the epoch (0: run until stopped)");
  app.add_option("--delay-ms", delay_ms, "wait this long (wall clock) for arm states after an instant before judging it")
      ->check(CLI::Range(0, 5000));
  app.add_option("--lcm-url", lcm_url, "LCM URL (default: the host configuration's)");
  app.add_flag("--check-config", check_only, "validate the configuration and exit");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? process::kExitOk : process::kExitConfig;
  }

  sim::Scenario scenario = sim::load_scenario(scenario_path);
  auto host = config::Node::load_file(host_path);
  auto env_node = host.map("envelope");
  const envelope::EnvelopeConfig envelope = envelope::parse_envelope_config(env_node);
  if (lcm_url.empty()) lcm_url = host.text("lcm_url", std::string(kDefaultLcmUrl));
  sim::ConstantSpeedMotion motion = scenario.motion;
  motion.epoch_ns = epoch_ns != 0 ? epoch_ns : clock::now_ns();
  if (check_only) {
    spdlog::info("configuration is valid");
    return process::kExitOk;
  }
  std::ofstream out(out_path);
  if (!out) throw config::Error("--out", out_path, "a writable file");

  const sim::TunnelWorld world(scenario.world_config());
  eval::TruthModel model(world, motion, envelope);
  const eval::TruthHeader h = eval::make_header(model, scenario.name, rate_hz);
  out << eval::header_json(h).dump() << "\n" << std::flush;

  Bus bus(lcm_url);
  std::deque<ArmSample> arm;
  bus.subscribe<tg::arm_state>(channel::kArmState, [&](const std::string&, const tg::arm_state& s, int64_t) {
    if (!s.link_ok) return;
    ArmSample a{motion.sim_time_ns(s.timestamp_ns), {}};
    for (size_t i = 0; i < 4; ++i) a.retraction_mm[i] = s.retraction_mm[i];
    if (!arm.empty() && a.t_ns <= arm.back().t_ns) return;
    arm.push_back(a);
    while (arm.size() > 2 && arm[1].t_ns < a.t_ns - 10 * clock::kNsPerS) arm.pop_front();
  });

  const double period_ns = 1e9 / rate_hz;
  int64_t k = std::max<int64_t>(0, static_cast<int64_t>(std::ceil(static_cast<double>(motion.sim_time_ns(clock::now_ns()) - motion.epoch_ns) / period_ns)));
  int direction = motion.direction >= 0 ? 1 : -1;
  if (!motion.profile().empty() && motion.profile().front().to_m_s < 0 && motion.speed_m_s == 0) direction = -1;
  std::map<int32_t, int8_t> class_of;
  int64_t samples = 0, last_t = motion.epoch_ns;
  spdlog::info("truth of '{}' at {:.0f} Hz (time scale {}), envelope zone {}-{} m, detection width {:.1f} m of arch; writing {}",
               scenario.name, rate_hz, motion.time_scale, envelope.zone_near_m, envelope.zone_far_m, model.width_arc_m(), out_path);
  while (!process::stop_requested()) {
    bus.handle(5);
    const int64_t now = clock::now_ns();
    for (;;) {
      const int64_t t = motion.epoch_ns + static_cast<int64_t>(std::llround(static_cast<double>(k) * period_ns));
      if (duration_s > 0 && t > motion.epoch_ns + static_cast<int64_t>(duration_s * 1e9)) {
        process::request_stop();
        break;
      }
      if (motion.wall_time_ns(t) + static_cast<int64_t>(delay_ms) * clock::kNsPerMs > now) break;
      if (const int d = motion.direction_at(t); d != 0) direction = d;
      std::vector<const eval::TruthObstacle*> fresh;
      const double s_now = motion.chainage_at(t);
      model.obstacles_near(s_now - 20.0, s_now + 30.0, &fresh);
      for (const auto* o : fresh) {
        class_of[o->id] = o->obstacle_class;
        out << eval::obstacle_json(*o).dump() << "\n";
      }
      const eval::TruthSample s = model.sample(t, retraction_at(arm, t), !arm.empty(), direction);
      out << eval::sample_json(s).dump() << "\n";
      bus.publish(channel::kSimTruth, eval::to_message(s, class_of));
      if (++samples % 200 == 0) model.forget_before(s_now - 100.0);
      last_t = t;
      ++k;
    }
    out.flush();
  }
  out << nlohmann::json{{"type", "end"}, {"t_ns", last_t}, {"samples", samples}}.dump() << "\n";
  out.close();
  spdlog::info("truth: {} samples written to {}", samples, out_path);
  return process::kExitOk;
}

}  // namespace

int main(int argc, char** argv) { return tg::process::run("tg-sim-truth", argc, argv, run_truth); }
