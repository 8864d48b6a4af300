// Decides when the fail-safe command replaces the pipeline's: a configured head silent for longer
// than its timeout, odometry or arm state too old, the arm controller's heartbeat frozen, or start-up
// before every head has been heard. Pure: times are passed in (monotonic ns).
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace tg::config {
class Node;
}

namespace tg::safety {

struct SafetyConfig {
  int head_silent_ms = 300;
  int odometry_stale_ms = 300;
  bool odometry_required = true;
  int arm_stale_ms = 500;          // no successful read, or arm_heartbeat unchanged, for this long
  bool arm_required = true;
};

SafetyConfig parse_safety_config(config::Node& node);

struct Verdict {
  uint16_t reasons = 0;     // modbus_map::FailsafeReason bits; 0 = no fail-safe
  std::string text;         // e.g. "head F1 silent for 412 ms"
  bool failsafe() const { return reasons != 0; }
};

// A verdict's causes without their figures, to count and log a cause once when it begins rather
// than each time its duration ticks: its "; "-separated parts, each cut before its first " (", ": "
// or " for " and a number ("waiting for head R1 (120 ms since start); head F1 silent for 412 ms; no
// view ahead of end B: 0 dense-map points ..." gives "waiting for head R1", "head F1 silent", "no
// view ahead of end B").
std::vector<std::string> failsafe_causes(const std::string& verdict_text);

class FailsafeMonitor {
 public:
  FailsafeMonitor(SafetyConfig config, std::vector<std::string> heads, int64_t start_ns);
  void heard_head(const std::string& head_id, int64_t now_ns);
  void heard_odometry(int64_t now_ns);
  // read_ns / heartbeat_changed_ns: from the Modbus link (nullopt: never read).
  void heard_arm(int64_t read_ns, int64_t heartbeat_changed_ns);
  void bad_input(const std::string& what, int64_t now_ns);
  Verdict evaluate(int64_t now_ns) const;

 private:
  SafetyConfig config_;
  std::vector<std::string> heads_;
  int64_t start_ns_;
  std::map<std::string, int64_t> head_heard_;
  std::optional<int64_t> odometry_heard_, arm_read_, arm_heartbeat_changed_;
  std::optional<int64_t> bad_input_ns_;
  std::string bad_input_what_;
};

}  // namespace tg::safety
