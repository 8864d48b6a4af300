// The livox driver against tg-livox-emu (our emulator of the published SDK v1 protocol) over UDP on
// loopback, in a network namespace of its own: discovery, handshake, configuration, streaming,
// noise tags, loss and reorder accounting, dual return, and a device restart.
#include <gtest/gtest.h>
#include <tg/lidar_chunk.hpp>

#include <csignal>

#include "common/clock.hpp"
#include "firmware/lidar/livox/livox_source.hpp"
#include "tests/support/child_process.hpp"
#include "tests/support/test_env.hpp"

namespace tg::lidar::livox {
namespace {

using namespace std::chrono_literals;

const char* kCode = "3WEDH7600101621";

struct Rig {
  std::string dir = test::temp_dir("tg-livox");
  std::unique_ptr<test::ChildProcess> emulator;
  explicit Rig(std::vector<std::string> extra = {}) {
    std::vector<std::string> argv{test::bin("tg-livox-emu"), "--broadcast-code", kCode, "--address", "127.0.0.2",
                                  "--broadcast-to", "127.0.0.1", "--extrinsic", "0.5", "-1", "90", "120", "0", "-35",
                                  "--restart-ms", "1500"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    emulator = std::make_unique<test::ChildProcess>(argv, dir + "/emu");
  }
  static LivoxSourceConfig config() {
    LivoxSourceConfig c;
    c.broadcast_code = kCode;
    c.host_ip = "127.0.0.1";
    c.lost_after_ms = 1000;
    return c;
  }
};

// Frames until n arrived or the time is up.
std::vector<LidarFrame> collect(LivoxSource& s, size_t n, std::chrono::milliseconds limit) {
  std::vector<LidarFrame> out;
  const auto end = std::chrono::steady_clock::now() + limit;
  while (out.size() < n && std::chrono::steady_clock::now() < end)
    if (auto f = s.next_frame(100)) out.push_back(std::move(*f));
  return out;
}

TEST(LivoxEmulator, DiscoversConfiguresAndStreamsFramesWithoutNoise) {
  Rig rig;
  LivoxSource source(Rig::config());
  const auto frames = collect(source, 6, 10s);
  ASSERT_EQ(frames.size(), 6U) << rig.emulator->err();
  EXPECT_EQ(source.state(), LinkState::kStreaming);
  EXPECT_EQ(source.firmware(), "6.1.0.3");
  ASSERT_TRUE(source.device_extrinsic());
  EXPECT_FLOAT_EQ(source.device_extrinsic()->yaw_deg, 90.0f);
  EXPECT_EQ(source.device_extrinsic()->z_mm, -35);
  // Whole frames (not the first, which starts when sampling does): 100 ms of 240 kHz firings less
  // the emulator's every-50th noise-tagged point.
  for (size_t i = 1; i + 1 < frames.size(); ++i) {
    EXPECT_NEAR(static_cast<double>(frames[i].points.size()), 24000.0 * 49 / 50, 300.0) << "frame " << i;
    EXPECT_EQ(frames[i].duration_ns, 100'000'000);
    if (i >= 2) {
      EXPECT_NEAR(static_cast<double>(frames[i].start_ns - frames[i - 1].start_ns), 1e8, 1e6);
    }
    // Boot-clock stamps mapped by arrival: frames are at most a few frame periods behind now.
    EXPECT_LT(std::llabs(clock::now_ns() - frames[i].start_ns), 2'000'000'000LL);
  }
  const auto c = source.counters();
  EXPECT_EQ(c.lost, 0);
  EXPECT_EQ(c.malformed, 0);
  EXPECT_EQ(c.restarts, 0);
  EXPECT_GT(source.extra().noise_dropped, 0);
  EXPECT_GT(source.extra().imu_samples, 0);  // 200 Hz IMU on its own port
}

TEST(LivoxEmulator, LostAndReorderedPacketsAreCounted) {
  Rig rig({"--drop-every", "100", "--swap-every", "37"});
  LivoxSource source(Rig::config());
  const auto frames = collect(source, 8, 10s);
  ASSERT_EQ(frames.size(), 8U) << rig.emulator->err();
  const auto c = source.counters();
  // ~2500 packets/s; every 100th dropped, every 37th sent after the next.
  ASSERT_GT(c.packets, 1000);
  EXPECT_NEAR(static_cast<double>(c.lost), static_cast<double>(c.packets) / 100.0, static_cast<double>(c.packets) / 300.0 + 2);
  EXPECT_NEAR(static_cast<double>(c.reordered), static_cast<double>(c.packets) / 37.0, static_cast<double>(c.packets) / 100.0 + 2);
  EXPECT_EQ(c.malformed, 0);
}

TEST(LivoxEmulator, DualReturnGivesSecondReturns) {
  Rig rig;
  auto cfg = Rig::config();
  cfg.return_mode = ReturnMode::kDual;
  LivoxSource source(cfg);
  const auto frames = collect(source, 3, 10s);
  ASSERT_EQ(frames.size(), 3U) << rig.emulator->err();
  size_t second = 0;
  for (const auto& p : frames[1].points) second += p.tag == tg::lidar_chunk::TAG_SECOND_RETURN;
  EXPECT_NEAR(static_cast<double>(second), 24000.0 * 49 / 50, 300.0);
  EXPECT_NEAR(static_cast<double>(frames[1].points.size()), 2 * 24000.0 * 49 / 50, 600.0);
}

TEST(LivoxEmulator, DeviceRestartIsDetectedAndStreamingResumes) {
  Rig rig;
  LivoxSource source(Rig::config());
  ASSERT_EQ(collect(source, 3, 10s).size(), 3U) << rig.emulator->err();
  rig.emulator->signal(SIGUSR1);  // the device reboots: 1.5 s of silence, then broadcasting again
  // The driver notices (1 s without data or heartbeat acks), rediscovers, reconfigures.
  const auto end = std::chrono::steady_clock::now() + 15s;
  while (source.counters().restarts == 0 && std::chrono::steady_clock::now() < end) source.next_frame(100);
  EXPECT_EQ(source.counters().restarts, 1) << rig.emulator->err();
  const auto after = collect(source, 3, 10s);
  EXPECT_EQ(after.size(), 3U);
  EXPECT_EQ(source.state(), LinkState::kStreaming);
  EXPECT_NE(source.counters().last_problem.find("silent"), std::string::npos) << source.counters().last_problem;
}

}  // namespace
}  // namespace tg::lidar::livox
