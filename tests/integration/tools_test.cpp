// The tools around the processes: configuration errors, the lcm-spy types jar (every channel
// decodable), and LCM log record/replay (a replayed log gives the same obstacles as the live run).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include "common/bus.hpp"
#include "tests/integration/support.hpp"
#include "tests/support/test_env.hpp"

namespace tg::itest {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;

std::string run(const std::string& cmd, int* rc = nullptr) {
  std::string out;
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  std::array<char, 1024> buf{};
  while (p && fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int status = p ? pclose(p) : -1;
  if (rc) *rc = WEXITSTATUS(status);
  return out;
}

struct BadConfig {
  std::string tool, yaml, expect_in_message;
};

TEST(Tools, ConfigurationErrorsExitWithCode2AndNameTheKey) {
  const std::string dir = test::temp_dir("tg-badconfig");
  const std::vector<BadConfig> cases = {
      {"tg-head", "head_id: F1\nscenario: s.yaml\nlidar: {driver: sim, mount: {xyz_m: [0,0,0], rpy_deg: [0,0,0]}}\nlidar_rate: 3\n",
       "lidar_rate"},
      {"tg-head", "head_id: F1\nscenario: s.yaml\nlidar: {driver: sim, mount: {xyz_m: [0,0], rpy_deg: [0,0,0]}}\n",
       "lidar.mount.xyz_m"},
      {"tg-host",
       "heads: [{id: F1, end: A}]\nenvelope: {margin_m: -0.03, actuators: [{name: arm, retract_direction: [0,-1], "
       "contour_m: [0,0,1,0,1,1]}]}\n",
       "envelope.margin_m"},
      {"tg-host", "heads: [{id: F1, end: A}]\nenvelope: {actuators: []}\nmodbus: {port: 99999}\n", "envelope.actuators"},
      {"tg-host", "heads: [{id: F1, end: A}]\nenvelope: {actuators: [{name: arm, retract_direction: [0,-1], contour_m: [0,0,1,0,1,1]}]}\nmodbus: {port: 99999}\n", "modbus.port"},
  };
  int i = 0;
  for (const auto& c : cases) {
    const std::string path = dir + "/bad" + std::to_string(i++) + ".yaml";
    std::ofstream(path) << c.yaml;
    int rc = 0;
    const std::string out = run(test::bin(c.tool) + " --config " + path, &rc);
    EXPECT_EQ(rc, 2) << c.tool << " " << path << "\n" << out;
    EXPECT_NE(out.find("'" + c.expect_in_message + "'"), std::string::npos) << out;
  }
  int rc = 0;
  std::string out = run(test::bin("tg-host") + " --config /nonexistent.yaml", &rc);
  EXPECT_EQ(rc, 2);
  EXPECT_NE(out.find("/nonexistent.yaml"), std::string::npos) << out;
  out = run(test::bin("tg-arm-sim") + " --port 0", &rc);
  EXPECT_EQ(rc, 2) << out;
  out = run(test::bin("tg-head") + " --confg x.yaml", &rc);
  EXPECT_EQ(rc, 2) << out;
  // A valid configuration passes the check without starting anything.
  out = run(test::bin("tg-host") + " --check-config --config " + test::source("deploy/config/demo/host.yaml"), &rc);
  EXPECT_EQ(rc, 0) << out;
}

TEST(Tools, TypesJarHoldsAClassForEveryLcmType) {
  const std::string jar = TG_TYPES_JAR;
  if (!test::exists(jar)) GTEST_SKIP() << "no types jar at " << jar << " (no JDK at build time)";
  const std::string listing = run("jar tf " + jar);
  int types = 0;
  for (const auto& e : std::filesystem::directory_iterator(test::source("proto"))) {
    if (e.path().extension() != ".lcm") continue;
    ++types;
    const std::string cls = "tg/" + e.path().stem().string() + ".class";
    EXPECT_NE(listing.find(cls), std::string::npos) << cls << " missing from " << jar;
  }
  EXPECT_GE(types, 9);
}

TEST(Tools, EveryChannelOfARunningSystemDecodesWithTheTypesJar) {
  const std::string jar = TG_TYPES_JAR;
  if (!test::exists(jar) || !test::exists(TG_DECODE_CHECK_DIR "/DecodeCheck.class")) {
    GTEST_SKIP() << "no types jar or decode checker (no JDK at build time)";
  }
  auto files = write_system("spy", 1520);
  test::ChildProcess arm({test::bin("tg-arm-sim"), "--port", "1520"}, files.dir + "/arm");
  test::ChildProcess host({test::bin("tg-host"), "--config", files.host}, files.dir + "/host");
  const std::string epoch = std::to_string(sim_epoch_ns());
  test::ChildProcess f1({test::bin("tg-head"), "--config", files.head_f1, "--sim-epoch-ns", epoch}, files.dir + "/f1");
  test::ChildProcess f2({test::bin("tg-head"), "--config", files.head_f2, "--sim-epoch-ns", epoch}, files.dir + "/f2");
  const std::string out = run("java -cp /usr/share/java/lcm.jar:" + jar + ":" TG_DECODE_CHECK_DIR
                              " DecodeCheck 'udpm://239.255.76.67:7667?ttl=0&recv_buf_size=16777216' 4 " + jar);
  std::map<std::string, std::string> decoded;
  // Java's LCM prints its own notices too: read only the checker's verdict lines.
  const std::regex verdict_line(R"(^(decoded|undecodable) (\S+) (\S+) (\d+)$)");
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (!std::regex_match(line, m, verdict_line)) continue;
    // LCM's UDP multicast provider publishes on LCM_SELF_TEST when an instance starts (its loopback
    // check): not a message of ours, seen when a process starts within the capture (CI under load).
    if (m[2] == "LCM_SELF_TEST") continue;
    EXPECT_EQ(m[1], "decoded") << m[2] << ": " << m[3];
    decoded[m[2]] = m[3];
  }
  const std::map<std::string, std::string> expected = {
      {"TG_LIDAR_F1", "tg.lidar_chunk"},      {"TG_LIDAR_F2", "tg.lidar_chunk"},
      {"TG_ODOM", "tg.odometry"},             {"TG_OBSTACLES", "tg.obstacle_list"},
      {"TG_RISK", "tg.risk_decision"},        {"TG_ARM_STATE", "tg.arm_state"},
      {"TG_HEARTBEAT_HOST", "tg.heartbeat"},  {"TG_HEARTBEAT_HEAD_F1", "tg.heartbeat"},
      {"TG_DEVICE_F1", "tg.device_status"},   {"TG_DEVICE_HOST", "tg.device_status"}};
  for (const auto& [ch, type] : expected) {
    ASSERT_TRUE(decoded.count(ch)) << ch << " not seen; checker said:\n" << out;
    EXPECT_EQ(decoded[ch], type) << ch;
  }
}

TEST(Tools, LcmSpyRunsHeadlessWithTheTypesJar) {
  if (!test::exists("/usr/bin/xvfb-run") || !test::exists("/usr/bin/import")) {
    GTEST_SKIP() << "xvfb-run or import (packages xvfb, imagemagick) not installed";
  }
  if (!test::exists(TG_TYPES_JAR)) GTEST_SKIP() << "no types jar at " << TG_TYPES_JAR;
  auto files = write_system("lcmspy", 1522);
  test::ChildProcess host({test::bin("tg-host"), "--config", files.host}, files.dir + "/host");
  test::ChildProcess f1({test::bin("tg-head"), "--config", files.head_f1, "--sim-epoch-ns", std::to_string(sim_epoch_ns())},
                        files.dir + "/f1");
  // The launcher must start lcm-spy on Java 17 (Debian's wrapper does not) and keep it running; the
  // screenshot is kept for people to look at (every channel with its decoded type and rate).
  const std::string shot = files.dir + "/lcm-spy.png";
  int rc = 0;
  const std::string out = run("TG_TYPES_JAR=" TG_TYPES_JAR " xvfb-run -a -s '-screen 0 1280x800x24' bash -c '" +
                                  test::source("deploy/lcm-spy.sh") + " & spy=$!; sleep 6; kill -0 $spy || exit 3; "
                                  "import -window root " + shot + "; kill $spy'",
                              &rc);
  EXPECT_EQ(rc, 0) << out;
  EXPECT_TRUE(test::exists(shot)) << out;
  EXPECT_EQ(out.find("Exception"), std::string::npos) << out;
  std::printf("lcm-spy screenshot: %s\n", shot.c_str());
}

std::map<int64_t, json> obstacle_cycles(const std::string& path) {
  std::map<int64_t, json> by_time;
  for (const auto& l : lines(path)) {
    const json j = json::parse(l)["message"];
    by_time[j["timestamp_ns"].get<int64_t>()] = j;
  }
  return by_time;
}

// Every field alike, the chainage (the one double: the odometry interpolated at the frame's time) to a
// micrometre: live and replayed, the host may hold a different pair of odometry samples around that
// time when it processes the frame, and two pairs of one constant speed differ in the last bit.
bool same_obstacles(json a, json b) {
  if (a.size() != b.size()) return false;
  for (auto* list : {&a, &b}) {
    for (auto& o : *list) o["chainage_m"] = std::llround(o["chainage_m"].get<double>() * 1e6);
  }
  return a == b;
}

TEST(Tools, ReplayedLogGivesTheSameObstaclesAsTheLiveRun) {
  if (!test::exists("/usr/bin/lcm-logger") || !test::exists("/usr/bin/lcm-logplayer")) {
    GTEST_SKIP() << "lcm-logger / lcm-logplayer not installed (package liblcm-bin)";
  }
  auto files = write_system("replay", 1521);
  {  // No arm controller in this test: the obstacles alone are compared.
    std::string host = test::read_file(files.host);
    host = std::regex_replace(host, std::regex("modbus:\\n"), "modbus:\n  enabled: false\n");
    std::ofstream(files.host) << host;
  }
  const std::string log = files.dir + "/run.lcmlog", live = files.dir + "/live.jsonl", replay = files.dir + "/replay.jsonl";
  {
    // lcm-logger's default receive buffer drops LiDAR chunk bursts: give it the project's URL
    // (Debian's lcm-logger rejects the short -l option its help lists; --lcm-url= works).
    test::ChildProcess logger({"/usr/bin/lcm-logger", "-q", "-f", "--lcm-url=" + std::string(kDefaultLcmUrl), "-c",
                               "TG_LIDAR_.*|TG_ODOM", log},
                              files.dir + "/logger");
    test::ChildProcess echo({test::bin("tg-lcm-echo"), "--channel", "TG_OBSTACLES"}, live.substr(0, live.size() - 6) + "-echo");
    test::ChildProcess host({test::bin("tg-host"), "--config", files.host}, files.dir + "/host-live");
    std::this_thread::sleep_for(300ms);
    test::ChildProcess f1({test::bin("tg-head"), "--config", files.head_f1, "--sim-epoch-ns", std::to_string(sim_epoch_ns())},
                          files.dir + "/f1");
    std::this_thread::sleep_for(5s);
    EXPECT_EQ(f1.stop(), 0);
    std::this_thread::sleep_for(500ms);
    EXPECT_EQ(host.stop(), 0);
    echo.stop();
    // lcm-logger writes from a queue and drops what is still queued when it is stopped: on a fresh
    // machine (CI, cold disk) the log lacked the run's last second. Stop it once the log has stopped
    // growing.
    auto log_size = [&] {
      std::error_code ec;
      const auto n = std::filesystem::file_size(log, ec);
      return ec ? std::uintmax_t{0} : n;
    };
    std::uintmax_t last = log_size();
    test::wait_until(
        [&] {
          std::this_thread::sleep_for(200ms);
          const std::uintmax_t now = log_size();
          const bool settled = now == last && now > 0;
          last = now;
          return settled;
        },
        10s);
    logger.stop();
    std::ofstream(live) << echo.out();
  }
  {
    test::ChildProcess echo({test::bin("tg-lcm-echo"), "--channel", "TG_OBSTACLES"}, files.dir + "/replay-echo");
    test::ChildProcess host({test::bin("tg-host"), "--config", files.host}, files.dir + "/host-replay");
    std::this_thread::sleep_for(300ms);
    int rc = 0;
    const std::string out = run("lcm-logplayer " + log, &rc);
    ASSERT_EQ(rc, 0) << out;
    std::this_thread::sleep_for(500ms);
    EXPECT_EQ(host.stop(), 0);
    echo.stop();
    std::ofstream(replay) << echo.out();
  }
  const auto a = obstacle_cycles(live), b = obstacle_cycles(replay);
  ASSERT_GT(a.size(), 30u) << "the live run produced too few cycles";
  size_t common = 0, same_input = 0, identical = 0;
  int64_t live_obstacles = 0;
  for (const auto& [t, la] : a) {
    auto it = b.find(t);
    if (it == b.end()) continue;
    ++common;
    live_obstacles += static_cast<int64_t>(la["obstacles"].size());
    if (la["map_points"] != it->second["map_points"]) continue;  // a frame lost on one side only
    ++same_input;
    if (same_obstacles(la["obstacles"], it->second["obstacles"])) ++identical;
    else ADD_FAILURE() << "cycle at " << t << " differs:\nlive   " << la.dump() << "\nreplay " << it->second.dump();
  }
  std::printf("replay: %zu live cycles, %zu replayed, %zu common, %zu with the same input, %zu identical, %lld live obstacles\n",
              a.size(), b.size(), common, same_input, identical, static_cast<long long>(live_obstacles));
  EXPECT_GE(common, a.size() * 9 / 10);
  EXPECT_GE(same_input, common * 9 / 10);
  EXPECT_EQ(identical, same_input);
  EXPECT_GT(live_obstacles, 0) << "nothing to compare: the scripted bracket was not seen";
}

}  // namespace
}  // namespace tg::itest
