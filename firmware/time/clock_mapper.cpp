#include "firmware/time/clock_mapper.hpp"

#include <algorithm>
#include <cstdlib>

namespace tg::timing {

void ClockMapper::anchor(int64_t diff) {
  anchored_ = true;
  offset_ns_ = diff;
  window_min_[0] = window_min_[1] = diff;
  window_count_ = 0;
  outliers_ = 0;
}

int64_t ClockMapper::to_ptp(int64_t device_ns) const {
  if (config_.clock == DeviceClock::kPtp) return device_ns - config_.tai_minus_utc_ns;
  return device_ns + offset_ns_;
}

int64_t ClockMapper::map(int64_t device_ns, int64_t arrival_ptp_ns) {
  if (config_.clock == DeviceClock::kPtp) {
    const int64_t mapped = device_ns - config_.tai_minus_utc_ns;
    const int64_t residual = arrival_ptp_ns - mapped;
    const bool off = std::llabs(residual) > config_.step_threshold_ns;
    // Count each episode of being off once; back in range ends it.
    if (off && ++outliers_ == config_.step_confirm_samples) ++steps_;
    if (!off) outliers_ = 0;
    anchored_ = true;
    last_residual_ns_ = residual;
    return mapped;
  }
  const int64_t diff = arrival_ptp_ns - device_ns;
  if (!anchored_) {
    anchor(diff);
  } else if (std::llabs(diff - offset_ns_) > config_.step_threshold_ns) {
    if (outliers_++ == 0) first_outlier_arrival_ns_ = arrival_ptp_ns;
    if (outliers_ >= config_.step_confirm_samples && arrival_ptp_ns - first_outlier_arrival_ns_ >= config_.step_confirm_ns) {
      ++steps_;
      anchor(diff);
    }
    // An isolated late packet (delay spike) leaves the estimate alone.
  } else {
    outliers_ = 0;
    window_min_[1] = window_count_ == 0 ? diff : std::min(window_min_[1], diff);
    if (++window_count_ >= config_.window_samples) {
      window_min_[0] = window_min_[1];
      window_count_ = 0;
    }
    // The smallest delay over the last one to two windows: follows drift in either direction.
    offset_ns_ = window_count_ == 0 ? window_min_[0] : std::min(window_min_[0], window_min_[1]);
  }
  last_residual_ns_ = arrival_ptp_ns - (device_ns + offset_ns_);
  return device_ns + offset_ns_;
}

}  // namespace tg::timing
