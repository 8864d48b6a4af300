// The system's outputs of a run, read from an lcm-logger file or gathered live from the bus.
#pragma once

#include <string>

#include "host/tools/eval/scorer.hpp"

namespace tg::eval {

struct LogCounts {
  int64_t events = 0, lists = 0, risks = 0, undecodable = 0;
};

// Reads TG_OBSTACLES and TG_RISK from an LCM event log; throws std::runtime_error when the file cannot
// be opened. Messages that do not decode are counted and skipped.
SystemRun read_lcm_log(const std::string& path, LogCounts* counts = nullptr);

}  // namespace tg::eval
