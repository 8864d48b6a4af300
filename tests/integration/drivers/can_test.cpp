// CAN odometry: the live SocketCAN test (needs CAN in the kernel and an interface; this machine has
// neither, so it reports itself skipped with the reason) and tg-head replaying a candump log onto
// TG_ODOM with its KIND_CAN device status.
#include <gtest/gtest.h>
#include <tg/device_status.hpp>
#include <tg/arm_state.hpp>
#include <tg/odometry.hpp>

#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <mutex>

#include "common/bus.hpp"
#include "firmware/can/can_bus.hpp"
#include "firmware/can/candump.hpp"
#include "tests/support/child_process.hpp"
#include "tests/support/test_env.hpp"

namespace tg::can {
namespace {

using namespace std::chrono_literals;

TEST(SocketCanLive, ReceivesFramesFromACanInterface) {
  const int fd = ::socket(PF_CAN, SOCK_RAW, 1 /* CAN_RAW */);
  if (fd < 0) {
    GTEST_SKIP() << "socket(PF_CAN) failed: " << std::strerror(errno)
                 << " -- this kernel has no CAN support (no vcan either); decoder and candump replay are tested instead";
  }
  ::close(fd);
  if (!test::exists("/sys/class/net/vcan0")) GTEST_SKIP() << "no vcan0 interface (modprobe vcan; ip link add vcan0 type vcan)";
  SocketCanBus bus(SocketCanConfig{"vcan0", {}, 100});
  ASSERT_TRUE(bus.open()) << bus.counters().last_problem;
  ASSERT_EQ(std::system("cansend vcan0 181#0A00000088130100"), 0);
  std::optional<CanFrame> f;
  for (int i = 0; i < 20 && !f; ++i) f = bus.read(50);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->id, 0x181U);
}

TEST(HeadCandump, ReplayedLogBecomesOdometryOnTheBus) {
  const std::string dir = test::temp_dir("tg-head-candump");
  {
    std::ofstream log(dir + "/drive.log");
    // Reference layout (firmware/can/README.md): 0x181, tachometer u32, speed u16 mm/s, direction.
    for (int i = 0; i < 300; ++i) {
      const uint32_t pulses = static_cast<uint32_t>(i * 10);  // 100 pulses/m: 0.1 m per 20 ms = 5 m/s
      CanFrame f;
      f.id = 0x181;
      f.len = 8;
      for (int k = 0; k < 4; ++k) f.data[static_cast<size_t>(k)] = static_cast<uint8_t>(pulses >> (8 * k));
      f.data[4] = 0x88;  // 5000 mm/s
      f.data[5] = 0x13;
      f.data[6] = 1;
      f.timestamp_ns = 1'700'000'000'000'000'000 + i * 20'000'000LL;
      log << format_candump_line(f, "can0") << "\n";
      if (i % 5 == 0) {
        // Arm controller: 0x281 retraction of the four actuators, int16 in 0.1 mm; 0x282 state + counter.
        CanFrame a;
        a.id = 0x281;
        a.len = 8;
        const int16_t tenths = static_cast<int16_t>(i * 10);  // the arm retracts 1 mm per frame
        a.data[0] = static_cast<uint8_t>(tenths);
        a.data[1] = static_cast<uint8_t>(tenths >> 8);
        a.timestamp_ns = f.timestamp_ns + 1000;
        log << format_candump_line(a, "can0") << "\n";
        CanFrame st;
        st.id = 0x282;
        st.len = 3;
        st.data = {1, static_cast<uint8_t>(i / 5), 0};
        st.timestamp_ns = f.timestamp_ns + 2000;
        log << format_candump_line(st, "can0") << "\n";
      }
    }
  }
  std::ofstream(dir + "/head.yaml") << "head_id: F1\n"
                                       "scenario: " << test::source("deploy/config/demo/scenario.yaml") << "\n"
                                       "lidar: {driver: sim, mount: {xyz_m: [1.0, 0.6, 4.5], rpy_deg: [0, -20, 0]}}\n"
                                       "odometry:\n"
                                       "  driver: candump\n"
                                       "  rate_hz: 100\n"
                                       "  candump: {file: drive.log, pace: recorded, timestamps: recorded}\n"
                                       "  layout:\n"
                                       "    start_chainage_m: 25000\n"
                                       "    pulses_per_m: 100\n"
                                       "    tachometer: {id: 0x181, start_bit: 0, length_bits: 32}\n"
                                       "    speed: {id: 0x181, start_bit: 32, length_bits: 16, scale: 0.001}\n"
                                       "    direction: {id: 0x181, start_bit: 48, length_bits: 2, forward: 1, reverse: 2}\n"
                                       "  arm:\n"
                                       "    retraction_mm:\n"
                                       "      - {id: 0x281, start_bit: 0, length_bits: 16, signed: true, scale: 0.1}\n"
                                       "      - {id: 0x281, start_bit: 16, length_bits: 16, signed: true, scale: 0.1}\n"
                                       "    state: {id: 0x282, start_bit: 0, length_bits: 8}\n"
                                       "    heartbeat: {id: 0x282, start_bit: 8, length_bits: 16}\n";
  Bus bus{std::string(kDefaultLcmUrl)};
  std::mutex m;
  std::vector<tg::odometry> odom;
  std::optional<tg::device_status> can_status;
  std::vector<tg::arm_state> arm;
  bus.subscribe<tg::arm_state>("TG_ARM_CAN_F1", [&](const std::string&, const tg::arm_state& a, int64_t) {
    const std::lock_guard lock(m);
    arm.push_back(a);
  });
  bus.subscribe<tg::odometry>("TG_ODOM", [&](const std::string&, const tg::odometry& o, int64_t) {
    const std::lock_guard lock(m);
    odom.push_back(o);
  });
  bus.subscribe<tg::device_status>("TG_DEVICE_F1", [&](const std::string&, const tg::device_status& s, int64_t) {
    const std::lock_guard lock(m);
    if (s.kind == tg::device_status::KIND_CAN) can_status = s;
  });
  test::ChildProcess head({test::bin("tg-head"), "--config", dir + "/head.yaml"}, dir + "/head");
  ASSERT_TRUE(test::wait_until([&] {
    bus.handle(20);
    const std::lock_guard lock(m);
    return !odom.empty() && odom.back().timestamp_ns == 1'700'000'000'000'000'000 + 299 * 20'000'000LL && can_status;
  }, 20s)) << head.err();
  const std::lock_guard lock(m);
  EXPECT_EQ(odom.back().source, "candump");
  EXPECT_NEAR(odom.back().chainage_m, 25000 + 299 * 0.1, 1e-6);
  EXPECT_NEAR(odom.back().speed_m_s, 5.0, 1e-9);
  EXPECT_EQ(static_cast<int>(odom.back().direction), static_cast<int>(tg::odometry::DIRECTION_FORWARD));
  for (size_t i = 1; i < odom.size(); ++i) ASSERT_GE(odom[i].chainage_m, odom[i - 1].chainage_m);
  EXPECT_EQ(can_status->driver, "candump");
  EXPECT_GT(can_status->frames, 0);
  EXPECT_EQ(can_status->malformed, 0);
  ASSERT_FALSE(arm.empty());
  EXPECT_EQ(arm.back().retraction_mm[0], 295);  // frame 295: 2950 tenths
  EXPECT_EQ(static_cast<int>(arm.back().controller_state), static_cast<int>(tg::arm_state::CONTROLLER_MOVING));
  EXPECT_EQ(arm.back().controller_heartbeat, 59);
}

}  // namespace
}  // namespace tg::can
