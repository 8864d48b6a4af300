// tg-host's Modbus-TCP link to the arm controller, on its own thread so that a slow or vanished
// controller never blocks the pipeline. Each cycle it writes the whole host block (with the heartbeat
// counter +1) and reads the arm block. The pipeline hands over its latest command with
// set_command(); a command older than command_max_age is replaced by the fail-safe command, so a
// stalled pipeline also retracts the arm. Connection loss: logged, reconnect with exponential backoff.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "proto/modbus_map.hpp"

namespace tg::config {
class Node;
}

namespace tg::output {

struct ModbusLinkConfig {
  std::string host = "127.0.0.1";
  int port = 502;
  int unit_id = 1;
  int response_timeout_ms = 100;
  int cycle_ms = 50;
  int reconnect_min_ms = 100;
  int reconnect_max_ms = 2000;
  int command_max_age_ms = 300;
};

ModbusLinkConfig parse_modbus_config(config::Node& node);

struct LinkStatus {
  bool connected = false;
  int64_t writes = 0;             // successful host-block writes
  int64_t failsafe_writes = 0;    // of which carried the fail-safe flag
  int64_t reads = 0;
  int64_t errors = 0;             // failed requests (timeouts, exceptions, resets)
  int64_t connects = 0;           // successful connections
  int64_t pipeline_stale = 0;     // cycles that replaced a stale command by the fail-safe
  std::string last_error;
};

struct ArmSample {
  modbus_map::ArmReport report;
  int64_t read_monotonic_ns = 0;
  int64_t heartbeat_changed_monotonic_ns = 0;  // when arm_heartbeat last changed
};

class ModbusLink {
 public:
  explicit ModbusLink(ModbusLinkConfig config);
  ~ModbusLink();
  ModbusLink(const ModbusLink&) = delete;
  ModbusLink& operator=(const ModbusLink&) = delete;

  void start();
  void stop();
  // The command to send from now on (heartbeat is filled in by the link). Wakes the link so that a
  // changed command (a fail-safe above all) goes out at once instead of at the next cycle.
  void set_command(const modbus_map::HostCommand& command, int64_t monotonic_ns);
  std::optional<ArmSample> arm() const;
  LinkStatus status() const;

 private:
  void run();

  ModbusLinkConfig config_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  bool changed_ = false;
  modbus_map::HostCommand command_ = modbus_map::failsafe_command(modbus_map::kReasonStartup);
  int64_t command_ns_ = 0;
  std::optional<ArmSample> arm_;
  LinkStatus status_;
  std::thread thread_;
};

}  // namespace tg::output
