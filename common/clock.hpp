// The one clock. Every sample on the train carries PTP time in int64 nanoseconds; on each computer
// the system clock is disciplined to PTP (phc2sys), so now_ns() is PTP time. Timeouts use the
// monotonic clock, which neither PTP corrections nor an operator can step.
#pragma once

#include <cstdint>
#include <ctime>

namespace tg::clock {

inline int64_t read_ns(clockid_t id) {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

// PTP-disciplined system time, ns since the epoch: for timestamps that leave the process.
inline int64_t now_ns() { return read_ns(CLOCK_REALTIME); }
// Monotonic time, ns: for timeouts and rates inside a process.
inline int64_t monotonic_ns() { return read_ns(CLOCK_MONOTONIC); }

inline constexpr int64_t kNsPerMs = 1'000'000;
inline constexpr int64_t kNsPerS = 1'000'000'000;

}  // namespace tg::clock
