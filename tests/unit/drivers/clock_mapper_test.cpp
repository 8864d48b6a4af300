// Device clocks onto PTP time: free-running clocks by arrival (minimum delay, drift, steps, delay
// bursts), PTP-stamping devices (TAI - UTC, unsynchronised devices flagged).
#include <gtest/gtest.h>

#include <random>

#include "firmware/time/clock_mapper.hpp"

namespace tg::timing {
namespace {

constexpr int64_t kPtp0 = 1'700'000'000'000'000'000;

TEST(ClockMapper, FreeClockTakesTheSmallestDelay) {
  ClockMapper m;
  std::mt19937 rng(1);
  std::uniform_int_distribution<int64_t> delay(100'000, 3'000'000);  // 0.1-3 ms of network and queueing
  int64_t last = 0;
  for (int i = 0; i < 1000; ++i) {
    const int64_t device = 42'000'000'000 + i * 1'000'000;
    last = m.map(device, kPtp0 + i * 1'000'000 + delay(rng));
  }
  // Mapped = device + (PTP - device) with the least delay seen: within the delay floor.
  EXPECT_NEAR(static_cast<double>(last - (kPtp0 + 999 * 1'000'000)), 100'000, 50'000);
  EXPECT_EQ(m.steps(), 0);
}

TEST(ClockMapper, FollowsDriftOfTheDeviceOscillator) {
  ClockMapperConfig c;
  c.window_samples = 100;
  ClockMapper m(c);
  // Device runs 50 ppm fast: over 10 s it gains 500 us; the estimate must follow within a window.
  for (int i = 0; i <= 10'000; ++i) {
    const int64_t ptp = kPtp0 + static_cast<int64_t>(i) * 1'000'000;
    const int64_t device = static_cast<int64_t>(static_cast<double>(i) * 1'000'000 * (1 + 50e-6));
    const int64_t mapped = m.map(device, ptp + 200'000);
    if (i > 1000) {
      ASSERT_NEAR(static_cast<double>(mapped - ptp), 200'000, 20'000) << i;
    }
  }
}

TEST(ClockMapper, ABurstOfDelayedPacketsIsNoStepButARealStepIs) {
  ClockMapper m;
  int i = 0;
  auto feed = [&](int n, int64_t device_jump, int64_t extra_delay) {
    for (int k = 0; k < n; ++k, ++i) m.map(device_jump + i * 1'000'000, kPtp0 + i * 1'000'000 + 200'000 + extra_delay);
  };
  feed(100, 0, 0);
  feed(100, 0, 60'000'000);  // 100 ms of packets 60 ms late (a loaded host): no step
  feed(100, 0, 0);
  EXPECT_EQ(m.steps(), 0);
  feed(1000, -5'000'000'000, 0);  // the device clock went back 5 s and stays there
  EXPECT_EQ(m.steps(), 1);
  EXPECT_NEAR(static_cast<double>(m.to_ptp(-5'000'000'000 + (i - 1) * 1'000'000) - (kPtp0 + (i - 1) * 1'000'000)), 200'000, 1000);
}

TEST(ClockMapper, PtpStampsAreTaiAndUnsynchronisedDevicesAreFlagged) {
  ClockMapper m(ClockMapperConfig{DeviceClock::kPtp});
  const int64_t tai = kPtp0 + 37'000'000'000;
  EXPECT_EQ(m.map(tai, kPtp0 + 300'000), kPtp0);
  EXPECT_EQ(m.last_residual_ns(), 300'000);
  EXPECT_EQ(m.steps(), 0);
  // A device that fell back to its boot clock while claiming PTP: far from arrival, counted once.
  for (int i = 0; i < 10; ++i) m.map(5'000'000'000 + i, kPtp0 + i);
  EXPECT_EQ(m.steps(), 1);
}

}  // namespace
}  // namespace tg::timing
