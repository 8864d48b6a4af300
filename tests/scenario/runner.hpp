// Runs one scenario through the real system: tg-arm-sim (Modbus-TCP), tg-host, tg-head for each head
// (the demo's mounts, this scenario), tg-sim-truth, lcm-logger, then tg-eval on the log. Every
// process is real and talks over real LCM multicast and Modbus on loopback; run inside a network
// namespace (tests/support/in_netns.sh). The scenario's time_scale makes it faster than real time;
// the arm controller's actuator rate is scaled with it so that the closed loop keeps its timing in
// simulated time.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace tg::scenario {

struct RunSpec {
  std::string name;                         // for the run's directory
  std::string scenario;                     // scenario file
  double duration_s = 20;                   // simulated seconds from the epoch
  std::vector<std::string> heads{"F1", "F2"};  // demo heads (deploy/config/demo/head-<id>.yaml)
  int modbus_port = 15020;
  std::string out_dir;                      // empty: a fresh temporary directory
  double time_scale = 0;                    // > 0: run a copy of the scenario at this time scale
};

struct RunResult {
  bool ok = false;          // every process ran and tg-eval scored
  std::string why;          // when not ok
  std::string dir;          // logs, truth, log, score.{md,json,png}
  std::string table;        // tg-eval's requirement table
  nlohmann::json score;     // tg-eval's JSON
  double wall_s = 0;
  std::string cpu;          // CPU time of each process over the run, as a share of one core
  nlohmann::json host_summary;  // tg-host's --summary-json (Modbus writes, fail-safe writes, cycles)
};

RunResult run_scenario(const RunSpec& spec);

// A requirement row of a score by the start of its text, and a number out of its "measured" text.
const nlohmann::json* requirement(const nlohmann::json& score, const std::string& starts_with);

}  // namespace tg::scenario
