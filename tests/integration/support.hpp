// Shared pieces of the integration tests: a scratch directory with the configs of a small
// simulated system, and readers of what the processes wrote.
#pragma once

#include <nlohmann/json_fwd.hpp>

#include <string>
#include <vector>

#include "tests/support/child_process.hpp"

namespace tg::itest {

struct SystemFiles {
  std::string dir;
  std::string scenario, head_f1, head_f2, host;
  std::string journal, control, host_summary, arm_summary;
};

// Writes a scenario (a bracket 140 mm proud in antenna 2's path, `ahead_m` ahead of the arm at
// start, train at 10 km/h), head configs F1 (with odometry) and F2, and a host config (the demo's
// envelope) with the given Modbus port and extra host YAML appended.
SystemFiles write_system(const std::string& name, int modbus_port, const std::string& host_extra = "",
                         double ahead_m = 10.0);

std::vector<std::string> lines(const std::string& path);
// Epoch for simulated sources: a little in the future so that every process starts before it.
int64_t sim_epoch_ns(int64_t delay_ms = 500);

}  // namespace tg::itest
