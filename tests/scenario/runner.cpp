#include "tests/scenario/runner.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <regex>
#include <sstream>
#include <thread>

#include "common/clock.hpp"
#include "firmware/sim/scenario.hpp"
#include "tests/support/child_process.hpp"
#include "tests/support/test_env.hpp"

namespace tg::scenario {
namespace {

std::string find_on_path(const std::string& tool) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin");
  for (std::string d; std::getline(dirs, d, ':');) {
    const std::string p = d + "/" + tool;
    if (access(p.c_str(), X_OK) == 0) return p;
  }
  return "";
}

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

// CPU seconds (user + system) a running process has used so far, from /proc.
double cpu_seconds(pid_t pid) {
  const std::string stat = test::read_file("/proc/" + std::to_string(pid) + "/stat");
  const auto close = stat.rfind(')');
  if (close == std::string::npos) return NAN;
  std::istringstream fields(stat.substr(close + 2));
  std::string f;
  double utime = 0, stime = 0;
  for (int i = 3; i <= 15 && fields >> f; ++i) {
    if (i == 14) utime = std::stod(f);
    if (i == 15) stime = std::stod(f);
  }
  return (utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

}  // namespace

const nlohmann::json* requirement(const nlohmann::json& score, const std::string& starts_with) {
  if (!score.contains("requirements")) return nullptr;
  for (const auto& r : score.at("requirements"))
    if (r.at("requirement").get<std::string>().rfind(starts_with, 0) == 0) return &r;
  return nullptr;
}

RunResult run_scenario(const RunSpec& spec) {
  RunResult r;
  const auto start = std::chrono::steady_clock::now();
  const std::string logger = find_on_path("lcm-logger");
  if (logger.empty()) {
    r.why = "lcm-logger (package liblcm-bin) is not installed";
    return r;
  }
  r.dir = spec.out_dir.empty() ? test::temp_dir("tg-scenario-" + spec.name) : spec.out_dir;
  std::filesystem::create_directories(r.dir);
  std::string scenario = std::filesystem::absolute(spec.scenario).string();
  if (spec.time_scale > 0) {
    // A copy at another time scale: the scenario's own motion block with time_scale replaced.
    std::string text = test::read_file(scenario);
    const std::regex key("time_scale: *[0-9.]+");
    const std::string k = std::to_string(spec.time_scale);
    if (std::regex_search(text, key)) {
      text = std::regex_replace(text, key, "time_scale: " + k);
    } else {  // a motion block in flow style or block style
      text = std::regex_replace(text, std::regex("\nmotion: *\\{"), "\nmotion: {time_scale: " + k + ", ");
      text = std::regex_replace(text, std::regex("\nmotion: *\n"), "\nmotion:\n  time_scale: " + k + "\n");
    }
    scenario = r.dir + "/scenario.yaml";
    write(scenario, text);
  }
  const double scale = sim::load_scenario(scenario).motion.time_scale;
  if (spec.time_scale > 0 && std::abs(scale - spec.time_scale) > 1e-9) {
    r.why = "could not set time_scale in a copy of " + spec.scenario + " (give it a motion: block)";
    return r;
  }

  // The demo's host configuration with these heads and this port; the demo's heads on this scenario.
  std::string host = test::read_file(test::source("deploy/config/demo/host.yaml"));
  std::string heads = "heads:\n";
  for (const auto& h : spec.heads) heads += "  - {id: " + h + ", end: " + (h[0] == 'F' ? "A" : "B") + "}\n";
  host = std::regex_replace(host, std::regex("heads:\\n(  - .*\\n)+"), heads);
  host = std::regex_replace(host, std::regex("port: 1502"), "port: " + std::to_string(spec.modbus_port));
  const std::string host_path = r.dir + "/host.yaml";
  write(host_path, host);
  std::vector<std::string> head_paths;
  for (const auto& h : spec.heads) {
    std::string cfg = test::read_file(test::source("deploy/config/demo/head-" + h + ".yaml"));
    cfg = std::regex_replace(cfg, std::regex("scenario: [^\\n]*"), "scenario: " + scenario);
    head_paths.push_back(r.dir + "/head-" + h + ".yaml");
    write(head_paths.back(), cfg);
  }

  const std::string log = r.dir + "/run.lcmlog", truth = r.dir + "/truth.jsonl";
  using test::ChildProcess;
  std::vector<std::unique_ptr<ChildProcess>> procs;
  auto start_process = [&](std::vector<std::string> argv, const std::string& name) {
    procs.push_back(std::make_unique<ChildProcess>(std::move(argv), r.dir + "/" + name));
    return procs.back().get();
  };
  ChildProcess* arm = start_process({test::bin("tg-arm-sim"), "--port", std::to_string(spec.modbus_port), "--rate-mm-s",
                                     std::to_string(200.0 * scale), "--summary-json", r.dir + "/arm-summary.json"},
                                    "arm");
  ChildProcess* hostp = start_process({test::bin("tg-host"), "--config", host_path, "--summary-json", r.dir + "/host-summary.json"}, "host");
  ChildProcess* log_p = start_process({logger, "-q", "-f", "-c", "TG_OBSTACLES|TG_RISK|TG_ODOM|TG_ARM_STATE|TG_EGO_MOTION|TG_SIM_TRUTH", log}, "logger");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  // Every simulated source of the run shares this epoch: a little ahead, so that all have started.
  const int64_t epoch = clock::now_ns() + 700 * clock::kNsPerMs;
  ChildProcess* truth_p = start_process({test::bin("tg-sim-truth"), "--scenario", scenario, "--host-config", host_path, "--sim-epoch-ns",
                                         std::to_string(epoch), "--out", truth, "--duration-s", std::to_string(spec.duration_s), "--rate-hz", "10"},
                                        "truth");
  std::vector<ChildProcess*> head_procs;
  for (size_t i = 0; i < spec.heads.size(); ++i) {
    head_procs.push_back(start_process({test::bin("tg-head"), "--config", head_paths[i], "--sim-epoch-ns", std::to_string(epoch)},
                                       "head-" + spec.heads[i]));
  }
  // The truth process stops by itself at the end of the simulated duration (plus its judging delay);
  // on a loaded machine it may fall behind, so it gets twice the nominal time and ten seconds more.
  const auto wall = std::chrono::milliseconds(static_cast<int64_t>(2.0 * spec.duration_s / scale * 1000.0) + 10'000);
  const auto exited = truth_p->wait(wall);
  {
    const double run_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::ostringstream cpu;
    for (auto& p : procs) {
      if (p.get() == truth_p) continue;
      char share[64];
      std::snprintf(share, sizeof share, "%.0f %%", 100.0 * cpu_seconds(p->pid()) / run_s);
      cpu << (cpu.tellp() > 0 ? ", " : "") << std::filesystem::path(p->name()).filename().string() << " " << share;
    }
    r.cpu = cpu.str() + " of one core over " + std::to_string(static_cast<int>(run_s)) + " s";
  }
  for (auto& p : procs)
    if (p.get() != truth_p && !p->running() && r.why.empty()) r.why = p->name() + " stopped early:\n" + p->err();
  for (auto* h : head_procs) h->stop();
  hostp->stop();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  log_p->stop();
  arm->stop();
  if (!exited) r.why += "tg-sim-truth did not finish in time:\n" + truth_p->err();
  if (!r.why.empty()) return r;

  ChildProcess eval({test::bin("tg-eval"), "--truth", truth, "--log", log, "--out-prefix", r.dir + "/score"}, r.dir + "/eval");
  const auto rc = eval.wait(std::chrono::seconds(120));
  r.table = eval.out();
  if (!rc || *rc != 0) {
    r.why = "tg-eval failed:\n" + eval.err();
    return r;
  }
  try {
    r.score = nlohmann::json::parse(test::read_file(r.dir + "/score.json"));
  } catch (const std::exception& e) {
    r.why = std::string("unreadable score.json: ") + e.what();
    return r;
  }
  try {
    r.host_summary = nlohmann::json::parse(test::read_file(r.dir + "/host-summary.json"));
  } catch (const std::exception& e) {
    r.why = std::string("unreadable host-summary.json: ") + e.what();
    return r;
  }
  r.ok = true;
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace tg::scenario
