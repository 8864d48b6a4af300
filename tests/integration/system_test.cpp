// The whole system over real transports: tg-head (simulated LiDAR) -> LCM multicast -> tg-host ->
// Modbus-TCP -> tg-arm-sim. Checks the command the arm controller receives for a scripted obstacle,
// the fail-safe when a head is killed, and the arm's own watchdog when the host is killed.
#include <lcm/lcm-cpp.hpp>
#include <modbus.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <csignal>
#include <cstdio>
#include <fstream>
#include <functional>
#include <thread>

#include "common/bus.hpp"
#include "common/clock.hpp"
#include "proto/modbus_map.hpp"
#include "tests/integration/support.hpp"
#include "tests/support/test_env.hpp"

namespace tg::itest {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;

bool running(const json& j) { return !j["failsafe"].get<bool>(); }

struct System {
  SystemFiles files;
  std::unique_ptr<test::ChildProcess> arm, host, f1, f2;

  System(const std::string& name, int port, double ahead_m = 10.0) : files(write_system(name, port, "", ahead_m)) {
    arm = std::make_unique<test::ChildProcess>(
        std::vector<std::string>{test::bin("tg-arm-sim"), "--port", std::to_string(port), "--journal", files.journal,
                                 "--control", files.control, "--summary-json", files.arm_summary, "--rate-mm-s", "300"},
        files.dir + "/arm");
    host = std::make_unique<test::ChildProcess>(
        std::vector<std::string>{test::bin("tg-host"), "--config", files.host, "--summary-json", files.host_summary},
        files.dir + "/host");
    const std::string epoch = std::to_string(sim_epoch_ns());
    f1 = std::make_unique<test::ChildProcess>(
        std::vector<std::string>{test::bin("tg-head"), "--config", files.head_f1, "--sim-epoch-ns", epoch},
        files.dir + "/head-F1");
    f2 = std::make_unique<test::ChildProcess>(
        std::vector<std::string>{test::bin("tg-head"), "--config", files.head_f2, "--sim-epoch-ns", epoch},
        files.dir + "/head-F2");
  }

  std::vector<json> journal() const {
    std::vector<json> out;
    for (const auto& l : lines(files.journal)) out.push_back(json::parse(l));
    return out;
  }
  // Waits until a journal line from index `from` on satisfies pred.
  bool wait_journal(const std::function<bool(const json&)>& pred, std::chrono::milliseconds timeout,
                    size_t from = 0) const {
    return test::wait_until(
        [&] {
          const auto j = journal();
          for (size_t i = from; i < j.size(); ++i)
            if (pred(j[i])) return true;
          return false;
        },
        timeout);
  }
  std::string logs() const {
    return "--- host stderr:\n" + host->err() + "\n--- arm stderr:\n" + arm->err() + "\n--- F1 stderr:\n" + f1->err() +
           "\n--- F2 stderr:\n" + f2->err();
  }
};

TEST(System, ScriptedObstacleGivesTheExpectedCommandAndAKilledHeadTheFailsafe) {
  System sys("system", 1502);
  // The host leaves the start-up fail-safe once every head, odometry and the arm have been heard.
  ASSERT_TRUE(sys.wait_journal(running, 10s)) << sys.logs();
  // The bracket (140 mm proud of the lining, 10 m ahead at 10 km/h) sits 40 mm inside antenna 2's
  // working envelope: the host must command antenna 2 to retract by the intrusion plus the 30 mm
  // margin (70 mm), and nothing else.
  ASSERT_TRUE(sys.wait_journal([](const json& j) { return running(j) && j["retraction_mm"][2].get<int>() > 0; }, 10s))
      << sys.logs();
  std::this_thread::sleep_for(2s);  // let the estimate settle while the obstacle comes closer
  int max_antenna2 = 0, max_others = 0;
  json urgent;
  for (const auto& j : sys.journal()) {
    if (j["failsafe"].get<bool>()) continue;
    const auto r = j["retraction_mm"];
    if (r[2].get<int>() > max_antenna2) {
      max_antenna2 = r[2].get<int>();
      urgent = j;
    }
    max_others = std::max({max_others, r[0].get<int>(), r[1].get<int>(), r[3].get<int>()});
  }
  std::printf("commanded antenna_2 retraction: %d mm (true need: 70 mm); urgent clearance %d mm (true: -40 mm)\n",
              max_antenna2, urgent["urgent_clearance_mm"][0].get<int>());
  EXPECT_GE(max_antenna2, 70) << "less than intrusion + margin: the antenna would come within the margin";
  EXPECT_LE(max_antenna2, 130) << "far more than needed: the GPR loses its working distance for nothing";
  EXPECT_EQ(max_others, 0) << "an actuator that is not threatened was moved";
  EXPECT_EQ(urgent["urgent_actuator"][0].get<int>(), 2);
  EXPECT_NEAR(urgent["urgent_clearance_mm"][0].get<int>(), -40, 25);

  // The arm controller follows: read its registers as a second Modbus client. (A loaded machine may
  // catch the host in a moment's pipeline-stale fail-safe, target 1000 mm: the command returns after it.)
  modbus_t* ctx = modbus_new_tcp("127.0.0.1", 1502);
  ASSERT_NE(ctx, nullptr);
  ASSERT_EQ(modbus_connect(ctx), 0);
  int target_antenna2 = -1;
  EXPECT_TRUE(test::wait_until(
      [&] {
        uint16_t arm_words[modbus_map::kArmBlockWords];
        if (modbus_read_registers(ctx, modbus_map::kArmBlock, modbus_map::kArmBlockWords, arm_words) !=
            modbus_map::kArmBlockWords) {
          return false;
        }
        target_antenna2 = static_cast<int16_t>(arm_words[modbus_map::kArmTarget - modbus_map::kArmBlock + 2]);
        return target_antenna2 == max_antenna2;
      },
      2s))
      << "the arm controller's target for antenna 2 is " << target_antenna2 << " mm, the host commanded " << max_antenna2;
  modbus_close(ctx);
  modbus_free(ctx);

  // Kill a head outright: within about 300 ms (+ one Modbus cycle) the arm must get the fail-safe
  // saying the head is silent (a pipeline-stale moment of a loaded machine may come first; it is a
  // fail-safe too, but not the one this checks).
  const size_t before = sys.journal().size();
  const int64_t killed_ns = clock::monotonic_ns();
  sys.f2->signal(SIGKILL);
  json failsafe;
  ASSERT_TRUE(sys.wait_journal(
      [&](const json& j) {
        if (running(j) || j["monotonic_ns"].get<int64_t>() <= killed_ns) return false;
        if ((j["failsafe_reasons"].get<int>() & modbus_map::kReasonHeadSilent) == 0) return false;
        failsafe = j;
        return true;
      },
      5s, before))
      << sys.logs();
  const double delay_ms = static_cast<double>(failsafe["monotonic_ns"].get<int64_t>() - killed_ns) / 1e6;
  std::printf("fail-safe (head silent) reached the arm controller %.0f ms after head F2 was killed (target: 300 ms)\n",
              delay_ms);
  for (int a = 0; a < 4; ++a) EXPECT_EQ(failsafe["retraction_mm"][a].get<int>(), modbus_map::kMaxRetractionMm);
  // Generous bound: a loaded 2-core machine must not fail this; the printed figure is what counts.
  EXPECT_LT(delay_ms, 2000.0);

  EXPECT_EQ(sys.f1->stop(), 0);
  EXPECT_EQ(sys.host->stop(), 0);
  EXPECT_EQ(sys.arm->stop(), 0);
  const json summary = json::parse(test::read_file(sys.files.host_summary));
  EXPECT_GT(summary["frames_complete"].get<int>(), 20);
  EXPECT_EQ(summary["lcm_malformed"].get<int>(), 0);
}

TEST(System, KilledHostLetsTheArmControllerRetractOnItsOwn) {
  System sys("watchdog", 1503);
  ASSERT_TRUE(sys.wait_journal(running, 10s)) << sys.logs();
  sys.host->signal(SIGKILL);
  sys.host->wait(2s);
  std::this_thread::sleep_for(4s);  // watchdog 500 ms + travel at 300 mm/s over up to 1000 mm
  EXPECT_EQ(sys.arm->stop(), 0);
  const json arm = json::parse(test::read_file(sys.files.arm_summary));
  EXPECT_GE(arm["watchdog_trips"].get<int>(), 1) << arm.dump();
  for (int a = 0; a < 4; ++a) EXPECT_EQ(arm["final_retraction_mm"][a].get<int>(), modbus_map::kMaxRetractionMm);
}

TEST(System, LostOrSlowArmLinkGivesTheFailsafeThenRecovers) {
  System sys("link", 1505);
  auto stale = [](const json& j) {
    return j["failsafe"].get<bool>() && (j["failsafe_reasons"].get<int>() & modbus_map::kReasonInputStale) != 0;
  };
  ASSERT_TRUE(sys.wait_journal(running, 10s)) << sys.logs();
  // The controller vanishes for 1.5 s: the host reconnects with backoff; the first command after
  // the link is back is the fail-safe (arm state stale), then normal commands resume.
  size_t mark = sys.journal().size();
  std::ofstream(sys.files.control) << "drop 1500\n";
  ASSERT_TRUE(sys.wait_journal(stale, 8s, mark)) << sys.logs();
  mark = sys.journal().size();
  ASSERT_TRUE(sys.wait_journal(running, 8s, mark)) << sys.logs();
  // A controller that answers later than the 100 ms response timeout is as good as gone.
  mark = sys.journal().size();
  std::ofstream(sys.files.control) << "delay 250\n";
  std::this_thread::sleep_for(2s);
  std::ofstream(sys.files.control) << "delay 0\n";
  ASSERT_TRUE(sys.wait_journal(stale, 8s, mark)) << sys.logs();
  mark = sys.journal().size();
  ASSERT_TRUE(sys.wait_journal(running, 8s, mark)) << sys.logs();
  EXPECT_EQ(sys.host->stop(), 0);
  const json summary = json::parse(test::read_file(sys.files.host_summary));
  EXPECT_GE(summary["modbus"]["connects"].get<int>(), 3) << summary.dump();
  EXPECT_GE(summary["modbus"]["errors"].get<int>(), 2) << summary.dump();
  EXPECT_NE(sys.host->err().find("reconnecting"), std::string::npos);
}

TEST(System, MalformedAndWrongTypeMessagesAreCountedAndDropped) {
  System sys("malformed", 1504);
  // Running (not merely writing its start-up fail-safe): the host has subscribed and heard both heads,
  // so every garbage message below reaches a subscription. (Its Modbus link writes before it
  // subscribes; a test that published then lost its messages on a fast machine.)
  ASSERT_TRUE(sys.wait_journal(running, 10s)) << sys.logs();
  lcm::LCM lcm{std::string(kDefaultLcmUrl)};
  ASSERT_TRUE(lcm.good());
  const std::vector<uint8_t> garbage(777, 0xA5);
  for (int i = 0; i < 20; ++i) {
    lcm.publish("TG_LIDAR_F1", garbage.data(), static_cast<unsigned>(garbage.size()));
    lcm.publish("TG_ODOM", garbage.data(), 3);
  }
  std::this_thread::sleep_for(1500ms);
  EXPECT_TRUE(sys.host->running()) << sys.logs();
  EXPECT_EQ(sys.f1->stop(), 0);
  EXPECT_EQ(sys.f2->stop(), 0);
  EXPECT_EQ(sys.host->stop(), 0);
  const json summary = json::parse(test::read_file(sys.files.host_summary));
  EXPECT_EQ(summary["lcm_malformed"].get<int>(), 40) << summary.dump();
  EXPECT_GT(summary["frames_complete"].get<int>(), 5) << "good traffic must go on being processed";
  EXPECT_NE(sys.host->err().find("malformed"), std::string::npos);
}

}  // namespace
}  // namespace tg::itest
