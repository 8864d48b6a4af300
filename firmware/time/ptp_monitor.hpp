// Reads ptp4l's state through its management socket (uds_address, /var/run/ptp4l by default), once a
// second and without blocking the caller: port state and offset from the master for the heartbeat,
// plus detection of steps of this computer's own clock (CLOCK_REALTIME against CLOCK_MONOTONIC), which
// a PTP servo or an operator causes and every time stamp taken across it inherits.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "firmware/time/ptp_management.hpp"

namespace tg::timing {

struct PtpMonitorConfig {
  std::string uds_path = "/var/run/ptp4l";
  int domain = 0;
  int poll_ms = 1000;
  int stale_after_ms = 3000;       // no answer for this long: state unknown
  int64_t clock_step_threshold_ns = 10'000'000;
  int64_t offset_warn_ns = 1'000'000;  // |offset| above this: degraded
};

struct PtpStatus {
  bool reachable = false;
  PortState port_state = PortState::kUnknown;
  int64_t offset_ns = 0;
  bool offset_valid = false;
  int64_t clock_steps = 0;         // steps of the system clock seen since start
  int64_t last_step_ns = 0;        // size of the last one
  int64_t requests = 0, responses = 0, malformed = 0;
  std::string detail;
};

class PtpMonitor {
 public:
  explicit PtpMonitor(PtpMonitorConfig config);
  ~PtpMonitor();
  PtpMonitor(const PtpMonitor&) = delete;
  PtpMonitor& operator=(const PtpMonitor&) = delete;
  // Sends requests when due and reads whatever answers arrived; never blocks.
  void poll();
  const PtpStatus& status() const { return status_; }

 private:
  PtpMonitorConfig config_;
  int fd_ = -1;
  std::string own_path_;
  uint16_t sequence_ = 0;
  int64_t next_poll_ns_ = 0, last_answer_ns_ = 0;
  int64_t realtime_minus_monotonic_ns_ = 0;
  bool have_clock_pair_ = false;
  PtpStatus status_;
};

// The heartbeat's PTP_* code of a port state.
int8_t heartbeat_ptp_state(const PtpStatus& s);

}  // namespace tg::timing
