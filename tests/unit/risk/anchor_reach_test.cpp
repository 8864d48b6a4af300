// A physics limit of the demo arm, measured on the exact geometry the scorer uses (the truth profile
// of tests/scenario/anchor_section.yaml): no retraction schedule within the actuators' travel clears
// its anchor section, however fast the actuators moved. The wires rise from the contact line, left
// of the mast, over the mast and antenna 1 to an anchor on the arch in antenna 1's path; in the arm's
// cross-section they sweep across its contour. To get below them the antenna would have to be
// retracted beyond them before they rise, and fully retracted it reaches into the running wires
// themselves. So the closed loop of that scenario cannot meet "no collision": the decision can only
// alarm (the train must stop). Should the arm or the scenario change so that a schedule exists, this
// test fails: then the scenario test's collision assertion can be raised.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <utility>
#include <vector>

#include "common/config.hpp"
#include "firmware/sim/scenario.hpp"
#include "firmware/sim/tunnel_world.hpp"
#include "host/envelope/arm_envelope.hpp"
#include "host/tools/eval/truth.hpp"
#include "tests/support/test_env.hpp"

namespace tg {
namespace {

envelope::EnvelopeConfig demo_envelope() {
  config::Node root = config::Node::load_file(test::source("deploy/config/demo/host.yaml"));
  config::Node env = root.map("envelope");
  return envelope::parse_envelope_config(env);
}

TEST(AnchorReach, NoRetractionScheduleClearsTheAnchorSectionOfTheScenario) {
  sim::Scenario scenario = sim::load_scenario(test::source("tests/scenario/anchor_section.yaml"));
  const sim::TunnelWorld world(scenario.world_config());
  const envelope::EnvelopeConfig env = demo_envelope();
  eval::TruthModel truth(world, scenario.motion, env);
  const auto near = truth.obstacles_near(0, scenario.length_m);
  ASSERT_EQ(near.size(), 1u);
  const eval::TruthObstacle& anchor = *near.front();
  ASSERT_EQ(anchor.kind, "anchor_section");
  ASSERT_LT(anchor.clearance_working_m, 0.0) << "the anchor does not even intrude";

  // Retractions of the arm (r0) and antenna 1 (r1) on a 25 mm grid up to the travel (antennas 2, 3
  // stay at 0: they are far from the wires). A cell is free at an arm position when every profile
  // point alongside the arm is at least the margin outside every posed contour.
  const int step_mm = 25, travel_mm = 1000, n = travel_mm / step_mm + 1;
  envelope::ArmEnvelope posed(env);
  // The first profile point of each 10 mm cell of the cross-section (for speed): a subset of the
  // profile can only make a retraction look possible, never impossible.
  std::map<std::pair<int, int>, eval::TruthObstacle::ProfilePoint> cells;
  for (const auto& q : anchor.profile)
    cells.emplace(std::pair<int, int>{static_cast<int>(std::floor(q.yz_m.x() / 0.01)), static_cast<int>(std::floor(q.yz_m.y() / 0.01))}, q);
  std::vector<std::vector<Eigen::Vector2d>> slices;
  const double step_m = 0.1;
  for (double c = anchor.s_min_m - 1.0; c <= anchor.s_max_m + 1.0; c += step_m) {
    std::vector<Eigen::Vector2d> alongside;
    for (const auto& [key, q] : cells)
      if (q.s_max_m >= c + env.arm_rear_x_m && q.s_min_m <= c + env.arm_front_x_m) alongside.push_back(q.yz_m);
    slices.push_back(std::move(alongside));
  }
  auto free_cells = [&](const std::vector<Eigen::Vector2d>& slice) {
    std::vector<char> free(static_cast<size_t>(n * n), 1);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        posed.set_retraction_mm({i * step_mm, j * step_mm, 0, 0});
        for (const auto& p : slice) {
          if (posed.clearance(p).plain_m < env.margin_m) {
            free[static_cast<size_t>(i * n + j)] = 0;
            break;
          }
        }
      }
    }
    return free;
  };
  // Reachable cells from the working position, slice by slice; within a slice the actuators may move
  // anywhere through free cells (infinitely fast: an upper bound on what any controller can do).
  std::set<std::pair<int, int>> reach{{0, 0}};
  double lost_at_m = NAN;
  for (size_t k = 0; k < slices.size() && !reach.empty(); ++k) {
    const auto free = free_cells(slices[k]);
    std::vector<std::pair<int, int>> stack;
    std::set<std::pair<int, int>> next;
    for (const auto& cell : reach)
      if (free[static_cast<size_t>(cell.first * n + cell.second)]) next.insert(cell), stack.push_back(cell);
    while (!stack.empty()) {
      const auto [i, j] = stack.back();
      stack.pop_back();
      for (int di = -1; di <= 1; ++di) {
        for (int dj = -1; dj <= 1; ++dj) {
          const int a = i + di, b = j + dj;
          if (a < 0 || b < 0 || a >= n || b >= n || !free[static_cast<size_t>(a * n + b)]) continue;
          if (next.insert({a, b}).second) stack.push_back({a, b});
        }
      }
    }
    reach = std::move(next);
    if (reach.empty()) lost_at_m = anchor.s_min_m - 1.0 + static_cast<double>(k) * step_m;
  }
  EXPECT_TRUE(reach.empty()) << "a retraction schedule clears the anchor: raise the scenario's collision assertion";
  // Where it is lost: the wires reach the mast and antenna 1 (the anchor is at the far end).
  EXPECT_GT(lost_at_m, anchor.s_min_m);
  EXPECT_LT(lost_at_m, anchor.s_max_m);
  std::printf("no collision-free retraction from arm position %.1f m on (anchor section %.1f .. %.1f m)\n", lost_at_m,
              anchor.s_min_m, anchor.s_max_m);
}

}  // namespace
}  // namespace tg
