// The register map checked by code we did not write: mbpoll (Debian's Modbus master) reads and writes
// tg-arm-sim per proto/modbus_register_map.md, including its exceptions and 32-bit word order.
#include <modbus.h>

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <map>
#include <regex>

#include "proto/modbus_map.hpp"
#include "tests/support/child_process.hpp"
#include "tests/support/test_env.hpp"

namespace tg::itest {
namespace {

using namespace std::chrono_literals;
constexpr int kPort = 1510;

struct Result {
  int rc;
  std::string text;
  std::map<int, std::string> values;  // mbpoll reference -> printed value
};

// Runs mbpoll once against the simulator (1-based references, as mbpoll counts).
Result mbpoll(const std::string& args) {
  const std::string cmd = "mbpoll -m tcp -a 1 -p " + std::to_string(kPort) + " -1 " + args + " 2>&1";
  Result r{-1, {}, {}};
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  std::array<char, 512> buf{};
  while (fgets(buf.data(), buf.size(), p)) r.text += buf.data();
  r.rc = WEXITSTATUS(pclose(p));
  const std::regex line(R"(\[(\d+)\]:\s+(\S+))");
  for (std::sregex_iterator it(r.text.begin(), r.text.end(), line), end; it != end; ++it) {
    r.values[std::stoi((*it)[1])] = (*it)[2];
  }
  return r;
}

class ModbusPeer : public ::testing::Test {
 protected:
  void SetUp() override {
    if (system("command -v mbpoll >/dev/null 2>&1") != 0) GTEST_SKIP() << "mbpoll is not installed (deploy/install-deps.sh installs it)";
    dir_ = test::temp_dir("tg-mbpoll");
    // Long watchdog: mbpoll writes once, it does not keep a heartbeat going.
    arm_ = std::make_unique<test::ChildProcess>(
        std::vector<std::string>{test::bin("tg-arm-sim"), "--port", std::to_string(kPort), "--watchdog-ms", "60000",
                                 "--rate-mm-s", "5000"},
        dir_ + "/arm");
    ASSERT_TRUE(test::wait_until([] { return mbpoll("-t 4 -r 201 -c 1 127.0.0.1").rc == 0; }, 5s)) << arm_->err();
  }
  std::string dir_;
  std::unique_ptr<test::ChildProcess> arm_;
};

using modbus_map::kArmRetraction;
using modbus_map::kCommandedRetraction;
int ref(uint16_t address) { return address + 1; }

TEST_F(ModbusPeer, InfoBlockAndStowedStartAsDocumented) {
  const auto info = mbpoll("-t 4 -r " + std::to_string(ref(modbus_map::kInfoMapVersion)) + " -c 2 127.0.0.1");
  ASSERT_EQ(info.rc, 0) << info.text;
  EXPECT_EQ(info.values.at(ref(modbus_map::kInfoMapVersion)), std::to_string(modbus_map::kMapVersion));
  EXPECT_EQ(info.values.at(ref(modbus_map::kInfoActuators)), "4");
  // Before any host, the host block holds the fail-safe and the arm is stowed.
  const auto host = mbpoll("-t 4 -r 1 -c 12 127.0.0.1");
  ASSERT_EQ(host.rc, 0) << host.text;
  EXPECT_EQ(host.values.at(ref(modbus_map::kFailsafe)), "1");
  EXPECT_EQ(host.values.at(ref(kCommandedRetraction + 2)), "1000");
}

TEST_F(ModbusPeer, WrittenCommandMovesTheActuatorAndIsReadBack) {
  // Heartbeat, then clear the fail-safe flag and command antenna 2 to 250 mm.
  ASSERT_EQ(mbpoll("-t 4 -r 1 127.0.0.1 7").rc, 0);
  ASSERT_EQ(mbpoll("-t 4 -r " + std::to_string(ref(modbus_map::kSystemState)) + " 127.0.0.1 1 0 0").rc, 0);
  const auto w = mbpoll("-t 4 -r " + std::to_string(ref(kCommandedRetraction)) + " 127.0.0.1 0 0 250 0");
  ASSERT_EQ(w.rc, 0) << w.text;
  std::this_thread::sleep_for(500ms);  // 5000 mm/s: 750 mm of travel takes 150 ms
  const auto arm = mbpoll("-t 4 -r " + std::to_string(ref(kArmRetraction)) + " -c 8 127.0.0.1");
  ASSERT_EQ(arm.rc, 0) << arm.text;
  EXPECT_EQ(arm.values.at(ref(kArmRetraction + 2)), "250");
  EXPECT_EQ(arm.values.at(ref(kArmRetraction + 0)), "0");
  EXPECT_EQ(arm.values.at(ref(modbus_map::kArmTarget + 2)), "250");
}

TEST_F(ModbusPeer, ExceptionsForOutOfMapOutOfRangeAndReadOnly) {
  const auto gap = mbpoll("-t 4 -r 61 -c 1 127.0.0.1");
  EXPECT_NE(gap.rc, 0);
  EXPECT_NE(gap.text.find("Illegal data address"), std::string::npos) << gap.text;
  const auto range = mbpoll("-t 4 -r " + std::to_string(ref(kCommandedRetraction)) + " 127.0.0.1 5000");
  EXPECT_NE(range.rc, 0);
  EXPECT_NE(range.text.find("Illegal data value"), std::string::npos) << range.text;
  const auto readonly = mbpoll("-t 4 -r " + std::to_string(ref(modbus_map::kArmHeartbeat)) + " 127.0.0.1 1");
  EXPECT_NE(readonly.rc, 0);
  EXPECT_NE(readonly.text.find("Illegal data address"), std::string::npos) << readonly.text;
  const auto coils = mbpoll("-t 0 -r 1 -c 1 127.0.0.1");
  EXPECT_NE(coils.rc, 0);
  EXPECT_NE(coils.text.find("Illegal function"), std::string::npos) << coils.text;
}

TEST_F(ModbusPeer, ThirtyTwoBitValuesUseBigEndianWordOrder) {
  const uint16_t distance = modbus_map::kObstacleBlock[0] + modbus_map::kObDistanceAhead;
  // mbpoll's -B is "big endian word order" (high word first), as the map documents.
  const auto w = mbpoll("-t 4:int -B -r " + std::to_string(ref(distance)) + " 127.0.0.1 70000");
  ASSERT_EQ(w.rc, 0) << w.text;
  const auto raw = mbpoll("-t 4:hex -r " + std::to_string(ref(distance)) + " -c 2 127.0.0.1");
  ASSERT_EQ(raw.rc, 0) << raw.text;
  EXPECT_EQ(raw.values.at(ref(distance)), "0x0001");
  EXPECT_EQ(raw.values.at(ref(distance + 1)), "0x1170");
  // And our own decoder reads the same number.
  modbus_t* ctx = modbus_new_tcp("127.0.0.1", kPort);
  ASSERT_EQ(modbus_connect(ctx), 0);
  modbus_map::HostWords words{};
  ASSERT_EQ(modbus_read_registers(ctx, 0, modbus_map::kHostBlockWords, words.data()), modbus_map::kHostBlockWords);
  modbus_close(ctx);
  modbus_free(ctx);
  modbus_map::HostCommand c;
  ASSERT_FALSE(modbus_map::decode(words, c));
  EXPECT_EQ(c.urgent[0].distance_ahead_mm, 70000u);
}

}  // namespace
}  // namespace tg::itest
