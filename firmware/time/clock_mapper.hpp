// Maps a device's time stamps (LiDAR, camera, CAN) onto PTP time, and detects when either clock
// steps. Two kinds of device clock:
//  - kPtp: the device is itself a PTP slave and stamps in the PTP timescale (TAI); PTP time here is
//    the PTP-disciplined system clock (UTC, clock.hpp), so the mapping subtracts the TAI-UTC offset.
//    A stamp far from its arrival time means the device is not synchronised: counted as a step.
//  - kFree: the device counts from its own boot (internal oscillator, PPS without a date). The offset
//    PTP - device is estimated from arrival times as the minimum of (arrival - stamp) over a sliding
//    window (the network only ever delays a packet), which follows oscillator drift; a jump of the
//    difference beyond the threshold on consecutive samples is a clock step, counted, and re-anchors.
// Pure: arrival times are passed in.
#pragma once

#include <cstdint>

namespace tg::timing {

enum class DeviceClock : uint8_t { kPtp, kFree };

struct ClockMapperConfig {
  DeviceClock clock = DeviceClock::kFree;
  int64_t tai_minus_utc_ns = 37'000'000'000;   // kPtp: PTP (TAI) - system (UTC), 37 s since 2017
  int64_t step_threshold_ns = 20'000'000;      // a difference this far from the estimate is a step
  int step_confirm_samples = 3;                // ... when seen on this many consecutive samples
  int64_t step_confirm_ns = 300'000'000;       // ... spanning this long: a burst of delayed packets (a
                                               // loaded host) ends sooner; a real step persists
  int window_samples = 200;                    // kFree: minimum over two windows of this many samples
};

class ClockMapper {
 public:
  explicit ClockMapper(ClockMapperConfig config = {}) : config_(config) {}

  // Feeds one stamp with the PTP time at which its data arrived; returns the stamp in PTP time.
  int64_t map(int64_t device_ns, int64_t arrival_ptp_ns);
  // Maps without learning (for other stamps of the same packet).
  int64_t to_ptp(int64_t device_ns) const;

  int64_t steps() const { return steps_; }
  bool anchored() const { return anchored_; }
  int64_t offset_ns() const { return offset_ns_; }  // PTP - device
  // Last (arrival - mapped stamp): the transport delay for kFree near 0 by construction, for kPtp the
  // real delay plus any sync error.
  int64_t last_residual_ns() const { return last_residual_ns_; }

 private:
  void anchor(int64_t diff);
  ClockMapperConfig config_;
  bool anchored_ = false;
  int64_t offset_ns_ = 0;
  int64_t window_min_[2] = {0, 0};
  int window_count_ = 0;
  int outliers_ = 0;
  int64_t first_outlier_arrival_ns_ = 0;
  int64_t steps_ = 0;
  int64_t last_residual_ns_ = 0;
};

}  // namespace tg::timing
