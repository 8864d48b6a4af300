// Scenario tests: each scenario of this folder through the real system (heads, host, arm controller,
// ground truth, logger, scorer; see runner.hpp), asserting the requirement-table figures the current
// pipeline meets. Figures it does not meet yet are in README.md ("Known shortfalls"), measured; the
// full table of every run is printed, and its files stay in the run's directory.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "tests/scenario/runner.hpp"
#include "tests/support/test_env.hpp"

namespace tg::scenario {
namespace {

RunResult run(const std::string& file, double duration_s, int port) {
  RunSpec spec;
  spec.name = file;
  spec.scenario = test::source("tests/scenario/" + file + ".yaml");
  spec.duration_s = duration_s;
  spec.modbus_port = port;
  RunResult r = run_scenario(spec);
  std::printf("---- %s (%.1f s wall, files in %s; CPU %s)\n%s\n", file.c_str(), r.wall_s, r.dir.c_str(), r.cpu.c_str(), r.table.c_str());
  if (r.ok) {
    // A host that falls behind sends the pipeline-stale fail-safe (every actuator retracted): the
    // clearances of such a run show the fail-safe, not the decision.
    const auto& m = r.host_summary["modbus"];
    std::printf("host: %d Modbus writes, %d of them the fail-safe, %d because the pipeline was stale\n", m["writes"].get<int>(),
                m["failsafe_writes"].get<int>(), m.value("pipeline_stale", 0));
  }
  return r;
}

const nlohmann::json& obstacle(const RunResult& r, int64_t id) {
  for (const auto& o : r.score["obstacles"])
    if (o["id"] == id) return o;
  static const nlohmann::json none = nlohmann::json::object();
  ADD_FAILURE() << "obstacle " << id << " never entered the zone";
  return none;
}

double number(const nlohmann::json& j, const char* key) {
  return j.contains(key) && j[key].is_number() ? j[key].get<double>() : NAN;
}

std::string pass(const RunResult& r, const std::string& requirement_start) {
  const auto* row = requirement(r.score, requirement_start);
  return row ? (*row)["pass"].get<std::string>() : "missing row";
}

// Skips when a tool is missing; fails when the run did not complete; checks that the host processed
// most instants (10 Hz, one cycle per instant with every head's frame) and decided on a good part of
// them (a host that has fallen behind registers a backlog's older instants only and decides on the
// newest: tg-host's summary counts both), so that a host that cannot keep up at all does not pass as
// merely slow.
#define REQUIRE_RUN(r, duration_s)                                                                      \
  do {                                                                                                  \
    if (!(r).ok && (r).why.find("not installed") != std::string::npos) GTEST_SKIP() << (r).why;        \
    ASSERT_TRUE((r).ok) << (r).why;                                                                     \
    const double instants_ = 10 * (duration_s - 1.5);                                                   \
    const double decided_ = (r).host_summary.value("cycles", 0.0);                                      \
    EXPECT_GT(decided_ + (r).host_summary.value("cycles_caught_up", 0.0), 0.6 * instants_)              \
        << "host cycles missing";                                                                       \
    EXPECT_GT(decided_, 0.3 * instants_) << "the host decided on too few instants";                     \
    EXPECT_GT((r).score["cycles"].get<double>(), 0.3 * instants_) << "obstacle lists missing";          \
  } while (0)

// An obstacle warned while its intruding part was at least `metres` ahead.
#define EXPECT_WARNED_AT_LEAST(r, id, metres)                                               \
  do {                                                                                      \
    const auto& o_ = obstacle(r, id);                                                       \
    EXPECT_TRUE(o_.value("warned", false)) << "obstacle " << (id) << " not warned";        \
    EXPECT_GE(number(o_, "first_warning_m"), metres) << "obstacle " << (id) << " warned late"; \
  } while (0)

TEST(Scenario, RaisedObjects) {
  const double d = 15.0;
  const auto r = run("raised_objects", d, 15021);
  REQUIRE_RUN(r, d);
  // The three that intrude are warned 3-20 m ahead; the wide ones from 15 m on.
  EXPECT_EQ(pass(r, "raised objects, cables intruding"), "yes");
  EXPECT_WARNED_AT_LEAST(r, 2, 10.0);  // the 10 mm bolt 100 mm proud: 16.1-16.4 m
  EXPECT_WARNED_AT_LEAST(r, 3, 15.0);
  EXPECT_WARNED_AT_LEAST(r, 6, 15.0);
  EXPECT_EQ(pass(r, "no collision"), "yes");
  EXPECT_EQ(pass(r, "safety margin"), "yes");  // the 10 mm bolt 100 mm proud: 40 mm (tg-risk-study)
  for (int id : {3, 6}) {
    EXPECT_LE(number(obstacle(r, id), "position_error_m"), 0.10) << id;
    EXPECT_LE(std::abs(number(obstacle(r, id), "clearance_error_m")), 0.06) << id;
  }
  EXPECT_EQ(r.score["false_alarms"].get<int>(), 0);
}

TEST(Scenario, Cables) {
  const double d = 20.0;
  const auto r = run("cables", d, 15022);
  REQUIRE_RUN(r, d);
  EXPECT_WARNED_AT_LEAST(r, 3, 15.0);  // 50 mm, 110 mm proud: inside antenna 3
  EXPECT_EQ(pass(r, "special cables"), "yes");
  EXPECT_LE(std::abs(number(obstacle(r, 3), "clearance_error_m")), 0.04);
  EXPECT_EQ(pass(r, "no collision"), "yes");
  EXPECT_EQ(pass(r, "safety margin"), "yes");
  EXPECT_EQ(r.score["false_alarms"].get<int>(), 0);
}

TEST(Scenario, CatenaryFrames) {
  const double d = 14.0;
  const auto r = run("catenary_frames", d, 15023);
  REQUIRE_RUN(r, d);
  EXPECT_WARNED_AT_LEAST(r, 1, 15.0);
  EXPECT_WARNED_AT_LEAST(r, 2, 15.0);
  EXPECT_EQ(pass(r, "no collision"), "yes");
  EXPECT_EQ(pass(r, "safety margin"), "yes");
  EXPECT_EQ(r.score["false_alarms"].get<int>(), 0);
}

TEST(Scenario, AnchorSection) {
  const double d = 14.0;
  const auto r = run("anchor_section", d, 15024);
  REQUIRE_RUN(r, d);
  EXPECT_WARNED_AT_LEAST(r, 1, 5.0);  // 7.6-8.7 m
  // No collision is not asserted: no retraction within the actuators' travel clears this anchor
  // (tests/unit/risk/anchor_reach_test.cpp); the train must stop (README.md, "Known shortfalls").
  EXPECT_EQ(r.score["false_alarms"].get<int>(), 0);
}

TEST(Scenario, CrossSectionChanges) {
  const double d = 18.0;
  const auto r = run("cross_section_changes", d, 15025);
  REQUIRE_RUN(r, d);
  // The 50 mm transition is seen well ahead; the niche (the lining steps away) is never warned; the
  // 120 mm narrowing is.
  EXPECT_TRUE(obstacle(r, 1).value("detected", false));
  EXPECT_GE(number(obstacle(r, 1), "first_detection_m"), 10.0);
  EXPECT_WARNED_AT_LEAST(r, 1, 10.0);  // 19.6 m
  EXPECT_FALSE(obstacle(r, 2).value("warned", true));
  EXPECT_WARNED_AT_LEAST(r, 3, 10.0);  // 20.0 m
  EXPECT_EQ(pass(r, "no collision"), "yes");
  EXPECT_EQ(pass(r, "safety margin"), "yes");
  EXPECT_EQ(r.score["false_alarms"].get<int>(), 0);
}

TEST(Scenario, CleanTunnel) {
  const double d = 20.0;
  const auto r = run("clean_tunnel", d, 15026);
  REQUIRE_RUN(r, d);
  EXPECT_TRUE(r.score["obstacles"].empty());
  EXPECT_EQ(r.score["false_alarms"].get<int>(), 0) << "a warning in a tunnel with nothing in it";
}

// Reversing with only end A's heads running: no view ahead of the leading end B. Every write while it
// moves blind is the fail-safe, for that reason, and the bracket it meets passes the retracted arm.
TEST(Scenario, ReversingWithNoHeadAtTheLeadingEndFailsSafe) {
  const double d = 20.0;
  const auto r = run("reverse_blind", d, 15028);
  REQUIRE_RUN(r, d);
  const auto& m = r.host_summary["modbus"];
  const double writes = m["writes"].get<double>(), failsafe = m["failsafe_writes"].get<double>();
  EXPECT_GT(writes, 10 * (d - 2)) << "the arm controller was not commanded (20 Hz)";
  EXPECT_GE(failsafe, 0.95 * writes) << "writes other than the fail-safe while nothing is seen ahead";
  bool no_view = false;
  for (const auto& [reason, episodes] : r.host_summary["failsafe_reasons"].items()) {
    no_view = no_view || reason.find("no view ahead of end B") != std::string::npos;
  }
  EXPECT_TRUE(no_view) << r.host_summary["failsafe_reasons"].dump();
  EXPECT_EQ(pass(r, "no collision"), "yes");
  EXPECT_EQ(pass(r, "safety margin"), "yes");
  // Fully retracted, antenna 2 is hundreds of millimetres clear of the bracket (40 mm inside it at
  // the working position).
  EXPECT_GE(number(obstacle(r, 1), "min_clearance_arm_m"), 0.2);
  EXPECT_EQ(r.score["false_alarms"].get<int>(), 0);
}

TEST(Scenario, MixedShort) {
  const double d = 40.0;
  const auto r = run("mixed_short", d, 15027);
  REQUIRE_RUN(r, d);
  EXPECT_EQ(pass(r, "anchor sections, catenary frames, cross-section changes"), "yes");
  EXPECT_EQ(pass(r, "raised objects, cables intruding"), "yes");
  EXPECT_EQ(pass(r, "raised objects >= 5 mm"), "yes");
  EXPECT_LE(number(obstacle(r, 1000000002), "position_error_m"), 0.05);  // a 15 mm bracket, 93 mm proud
  EXPECT_EQ(pass(r, "no collision"), "yes");
  EXPECT_EQ(pass(r, "safety margin"), "yes");
  EXPECT_LE(r.score["false_alarms"].get<int>(), 1);
}

}  // namespace
}  // namespace tg::scenario
