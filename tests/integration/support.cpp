#include "tests/integration/support.hpp"

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "common/clock.hpp"
#include "tests/support/test_env.hpp"

namespace tg::itest {

namespace {
void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }
}  // namespace

SystemFiles write_system(const std::string& name, int port, const std::string& host_extra, double ahead_m) {
  SystemFiles f;
  f.dir = test::temp_dir("tg-" + name);
  f.scenario = f.dir + "/scenario.yaml";
  f.head_f1 = f.dir + "/head-F1.yaml";
  f.head_f2 = f.dir + "/head-F2.yaml";
  f.host = f.dir + "/host.yaml";
  f.journal = f.dir + "/arm-journal.jsonl";
  f.control = f.dir + "/arm-control";
  f.host_summary = f.dir + "/host-summary.json";
  f.arm_summary = f.dir + "/arm-summary.json";
  std::ostringstream sc;
  // Arm leading face at x = +0.75 m: the bracket at chainage 0.75 + ahead_m is ahead_m ahead at start.
  sc << "name: " << name << "\n"
     << "tunnel: {section: double_track_default, length_m: 300}\n"
     << "motion: {start_chainage_m: 0, speed_kmh: 10, direction: forward}\n"
     << "obstacles:\n"
     << "  - {id: 1, type: raised_object, size_m: [0.10, 0.15, 0.14], on_lining: {chainage_m: " << 0.75 + ahead_m
     << ", angle_deg: 67.0}}\n";
  write(f.scenario, sc.str());
  write(f.head_f1,
        "head_id: F1\nscenario: scenario.yaml\n"
        "lidar: {driver: sim, mount: {xyz_m: [1.0, 0.6, 4.5], rpy_deg: [0, -20, 0]}, sim: {seed: 11}}\n"
        "odometry: {driver: sim, rate_hz: 50}\n");
  write(f.head_f2,
        "head_id: F2\nscenario: scenario.yaml\n"
        "lidar: {driver: sim, mount: {xyz_m: [1.0, -0.6, 4.5], rpy_deg: [0, -42, 0]}, sim: {seed: 12}}\n");
  // The demo host config with this test's heads and port.
  std::string host = test::read_file(test::source("deploy/config/demo/host.yaml"));
  host = std::regex_replace(host, std::regex("heads:\\n(  - .*\\n)+"), "heads:\n  - {id: F1, end: A}\n  - {id: F2, end: A}\n");
  host = std::regex_replace(host, std::regex("port: 1502"), "port: " + std::to_string(port));
  write(f.host, host + host_extra);
  return f;
}

std::vector<std::string> lines(const std::string& path) {
  std::vector<std::string> out;
  std::ifstream in(path);
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) out.push_back(l);
  return out;
}

int64_t sim_epoch_ns(int64_t delay_ms) { return clock::now_ns() + delay_ms * clock::kNsPerMs; }

}  // namespace tg::itest
