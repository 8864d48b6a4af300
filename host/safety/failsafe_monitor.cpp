#include "host/safety/failsafe_monitor.hpp"

#include <algorithm>
#include <cctype>
#include <string_view>

#include "common/clock.hpp"
#include "common/config.hpp"
#include "proto/modbus_map.hpp"

namespace tg::safety {

SafetyConfig parse_safety_config(config::Node& n) {
  SafetyConfig c;
  c.head_silent_ms = static_cast<int>(n.integer("head_silent_ms", {50, 10000, "ms"}, c.head_silent_ms));
  c.odometry_stale_ms = static_cast<int>(n.integer("odometry_stale_ms", {50, 10000, "ms"}, c.odometry_stale_ms));
  c.odometry_required = n.boolean("odometry_required", c.odometry_required);
  c.arm_stale_ms = static_cast<int>(n.integer("arm_stale_ms", {50, 10000, "ms"}, c.arm_stale_ms));
  c.arm_required = n.boolean("arm_required", c.arm_required);
  n.finish();
  return c;
}

FailsafeMonitor::FailsafeMonitor(SafetyConfig config, std::vector<std::string> heads, int64_t start_ns)
    : config_(config), heads_(std::move(heads)), start_ns_(start_ns) {}

void FailsafeMonitor::heard_head(const std::string& id, int64_t now) { head_heard_[id] = now; }
void FailsafeMonitor::heard_odometry(int64_t now) { odometry_heard_ = now; }
void FailsafeMonitor::heard_arm(int64_t read_ns, int64_t hb_ns) {
  arm_read_ = read_ns;
  arm_heartbeat_changed_ = hb_ns;
}
void FailsafeMonitor::bad_input(const std::string& what, int64_t now) {
  bad_input_ns_ = now;
  bad_input_what_ = what;
}

std::vector<std::string> failsafe_causes(const std::string& text) {
  std::vector<std::string> out;
  for (size_t from = 0; from < text.size();) {
    size_t end = text.find("; ", from);
    if (end == std::string::npos) end = text.size();
    const std::string_view part(text.data(), end);  // searched from `from`: this part, not beyond it
    size_t cut = std::min(part.find(" (", from), part.find(": ", from));
    // A duration ("silent for 412 ms"), not a "waiting for head R1".
    for (size_t f = part.find(" for ", from); f < cut; f = part.find(" for ", f + 1)) {
      if (f + 5 < part.size() && std::isdigit(static_cast<unsigned char>(part[f + 5]))) cut = f;
    }
    out.push_back(text.substr(from, std::min(cut, end) - from));
    from = end + 2;
  }
  return out;
}

Verdict FailsafeMonitor::evaluate(int64_t now) const {
  Verdict v;
  auto add = [&](uint16_t reason, const std::string& text) {
    v.reasons |= reason;
    v.text += (v.text.empty() ? "" : "; ") + text;
  };
  auto ms = [](int64_t ns) { return std::to_string(ns / clock::kNsPerMs); };
  for (const auto& h : heads_) {
    auto it = head_heard_.find(h);
    if (it == head_heard_.end()) {
      add(modbus_map::kReasonStartup, "waiting for head " + h + " (" + ms(now - start_ns_) + " ms since start)");
    } else if (now - it->second > config_.head_silent_ms * clock::kNsPerMs) {
      add(modbus_map::kReasonHeadSilent, "head " + h + " silent for " + ms(now - it->second) + " ms");
    }
  }
  if (config_.odometry_required) {
    if (!odometry_heard_) {
      add(modbus_map::kReasonStartup, "waiting for odometry");
    } else if (now - *odometry_heard_ > config_.odometry_stale_ms * clock::kNsPerMs) {
      add(modbus_map::kReasonInputStale, "odometry silent for " + ms(now - *odometry_heard_) + " ms");
    }
  }
  if (config_.arm_required) {
    if (!arm_read_) {
      add(modbus_map::kReasonStartup, "waiting for the arm controller");
    } else if (now - *arm_read_ > config_.arm_stale_ms * clock::kNsPerMs) {
      add(modbus_map::kReasonInputStale, "arm state not read for " + ms(now - *arm_read_) + " ms");
    } else if (now - *arm_heartbeat_changed_ > config_.arm_stale_ms * clock::kNsPerMs) {
      add(modbus_map::kReasonInputStale, "arm heartbeat frozen for " + ms(now - *arm_heartbeat_changed_) + " ms");
    }
  }
  // Bad input holds the fail-safe for one head timeout after it was last seen.
  if (bad_input_ns_ && now - *bad_input_ns_ < config_.head_silent_ms * clock::kNsPerMs) {
    add(modbus_map::kReasonBadInput, bad_input_what_);
  }
  return v;
}

}  // namespace tg::safety
