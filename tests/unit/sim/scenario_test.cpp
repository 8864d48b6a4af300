// Scenario files: every form of every obstacle class, and bad input (unknown type, negative size,
// overlapping geometry, a form for another class, an obstacle behind the lining, malformed YAML)
// named by entry and field; the seeded generator: every class, deterministic block by block, no
// overlaps, bounded memory over 10 km.
#include <gtest/gtest.h>

#include <fstream>
#include <map>

#include "common/config.hpp"
#include "firmware/sim/obstacle_builders.hpp"
#include "firmware/sim/scenario.hpp"

namespace tg::sim {
namespace {

config::Error parse_error(const std::string& yaml) {
  try {
    auto n = config::Node::parse(yaml);
    parse_scenario(n);
  } catch (const config::Error& e) {
    return e;
  }
  ADD_FAILURE() << "accepted:\n" << yaml;
  return config::Error("", "", "");
}

const char* kEveryClass = R"(
name: every-class
tunnel: {length_m: 500, alignment: {radius_m: 6000, turn: right}, lining: {roughness_mm: 2, joint_spacing_m: 10}}
motion:
  start_chainage_m: 10
  time_scale: 2
  profile:
    - {to_kmh: 10, accel_m_s2: 0.5, hold_s: 20}
    - {to_kmh: -5, accel_m_s2: 0.5}
odometry: {scale_error: 0.01, pulses_per_m: 100, slip_fraction: 0.02}
obstacles:
  - {type: raised_object, bolt: {chainage_m: 20, angle_deg: 67, diameter_m: 0.005, height_m: 0.06}}
  - {type: raised_object, size_m: [0.03, 0.01, 0.08], on_lining: {chainage_m: 22, angle_deg: 80}}
  - {type: cable, diameter_m: 0.02, along_lining: {from_chainage_m: 30, to_chainage_m: 40, angle_deg: 60, sag_m: 0.02}}
  - {type: catenary_frame, cantilever: {chainage_m: 50}}
  - {type: anchor_section, anchor: {from_chainage_m: 60, length_m: 30}}
  - {type: cross_section_change, transition: {from_chainage_m: 100, depth_m: 0.04}}
  - {type: cross_section_change, niche: {chainage_m: 120, side: right}}
)";

TEST(Scenario, EveryClassHasAFormAndTheTunnelItsSettings) {
  auto n = config::Node::parse(kEveryClass);
  const Scenario s = parse_scenario(n);
  ASSERT_EQ(s.obstacles.size(), 7u);
  std::map<std::string, int> kinds;
  for (const auto& o : s.obstacles) ++kinds[o.kind];
  EXPECT_EQ(kinds.size(), obstacle_kinds().size());
  EXPECT_NEAR(s.alignment.radius_m(), -6000.0, 1e-6);
  EXPECT_NEAR(s.lining.roughness_m, 0.002, 1e-12);
  EXPECT_EQ(s.motion.time_scale, 2.0);
  EXPECT_EQ(s.motion.profile().size(), 2u);
  EXPECT_NEAR(s.odometry.scale_error, 0.01, 1e-12);
  EXPECT_EQ(s.obstacles[0].id, 1);
  EXPECT_EQ(s.obstacles[6].id, 7);
  EXPECT_EQ(s.obstacles[6].shape, ObstacleShape::kRecess);
  // The sagging cable is a polyline of round pieces, capped at its two ends only.
  EXPECT_GT(s.obstacles[2].more_parts.size(), 30u);
  EXPECT_FALSE(s.obstacles[2].cap1);
  EXPECT_TRUE(s.obstacles[2].more_parts.back().cap1);
}

TEST(Scenario, BadInputNamesTheEntryAndTheField) {
  const std::string head = "tunnel: {}\nobstacles:\n  - {type: raised_object, bolt: {chainage_m: 5, angle_deg: 67, diameter_m: 0.01, height_m: 0.1}}\n";
  auto e = parse_error(head + "  - {type: spaceship, size_m: [1, 1, 1], centre_m: [2, 0, 7]}\n");
  EXPECT_EQ(e.key(), "obstacles[1].type");
  EXPECT_EQ(e.value(), "spaceship");
  e = parse_error(head + "  - {type: raised_object, bolt: {chainage_m: 9, angle_deg: 67, diameter_m: -0.01, height_m: 0.1}}\n");
  EXPECT_EQ(e.key(), "obstacles[1].bolt.diameter_m");
  e = parse_error(head + "  - {type: cable, diameter_m: 0.01, along_lining: {from_chainage_m: 9, to_chainage_m: 12, angle_deg: 67, sag_m: -1}}\n");
  EXPECT_EQ(e.key(), "obstacles[1].along_lining.sag_m");
  // A second bolt through the first one.
  e = parse_error(head + "  - {type: raised_object, bolt: {chainage_m: 5.004, angle_deg: 67, diameter_m: 0.01, height_m: 0.1}}\n");
  EXPECT_EQ(e.key(), "obstacles[1].bolt");
  EXPECT_NE(e.value().find("obstacles[0].bolt"), std::string::npos) << e.value();
  // A cable standing on the bolt's spot.
  e = parse_error(head + "  - {type: cable, diameter_m: 0.05, along_lining: {from_chainage_m: 4, to_chainage_m: 6, angle_deg: 67}}\n");
  EXPECT_EQ(e.key(), "obstacles[1].along_lining");
  e = parse_error(head + "  - {type: cable, cantilever: {chainage_m: 9}}\n");
  EXPECT_EQ(e.key(), "obstacles[1].cantilever");
  e = parse_error(head + "  - {type: cable, diameter_m: 0.01}\n");
  EXPECT_EQ(e.key(), "obstacles[1]");
  e = parse_error(head + "  - {type: raised_object, size_m: [0.1, 0.1, 0.1], centre_m: [9, 0, 20]}\n");  // in the rock
  EXPECT_EQ(e.key(), "obstacles[1].size_m");
  e = parse_error(head + "  - {id: 1, type: raised_object, size_m: [0.1, 0.1, 0.1], centre_m: [9, 0, 5]}\n");
  EXPECT_EQ(e.key(), "obstacles[1].id");
  e = parse_error(head + "  - {type: raised_object, bolt: {chainage_m: 9, angle_deg: 67, diameter_m: 0.01, height_m: 0.1, colour: red}}\n");
  EXPECT_EQ(e.key(), "obstacles[1].bolt.colour");
  e = parse_error("tunnel: {alignment: {radius_m: 1200, turn: left}}\n");
  EXPECT_EQ(e.key(), "tunnel.alignment.radius_m");
  e = parse_error("tunnel: {}\nmotion: {profile: [{to_kmh: 500}]}\n");
  EXPECT_EQ(e.key(), "motion.profile[0].to_kmh");
  e = parse_error("tunnel: {}\ngenerator: {seed: 1, raised_width_m: [0.03, 0.005]}\n");
  EXPECT_EQ(e.key(), "generator.raised_width_m");
  e = parse_error("tunnel: {length_m: [oops\n");
  EXPECT_EQ(e.key(), "<file>");
}

TEST(Scenario, AMissingFileIsAConfigError) {
  EXPECT_THROW(load_scenario("/nonexistent/scenario.yaml"), config::Error);
}

TEST(Generator, MakesEveryClassAtTheirRatesWithoutOverlaps) {
  const CrossSection section = default_double_track_section();
  GeneratorConfig g;
  g.seed = 42;
  std::map<std::string, int> kinds;
  std::vector<Obstacle> all;
  for (int64_t b = 0; b < 20; ++b) {
    const auto block = generate_block(g, section, 1e9, b, {});
    for (const auto& o : block) {
      ++kinds[o.kind];
      EXPECT_GE(o.s_min(), b * g.block_m);
      EXPECT_LT(o.s_max(), (b + 1) * g.block_m);
      for (const auto& p : block) {
        if (p.id != o.id) {
          EXPECT_FALSE(obstacles_overlap(o, p)) << o.id << " and " << p.id;
        }
      }
    }
  }
  EXPECT_EQ(kinds["catenary_frame"], 40);      // every 50 m over 2 km
  EXPECT_GT(kinds["raised_object"], 30);       // 30 per km
  EXPECT_GT(kinds["cable"], 4);
  EXPECT_GT(kinds["cross_section_change"], 3);  // niches and transitions
  EXPECT_GE(kinds["anchor_section"], 1);
}

TEST(Generator, ABlockIsTheSameWhenMadeAgainInAnyOrder) {
  const CrossSection section = default_double_track_section();
  GeneratorConfig g;
  g.seed = 7;
  const auto a = generate_block(g, section, 1e9, 13, {});
  generate_block(g, section, 1e9, 2, {});
  const auto b = generate_block(g, section, 1e9, 13, {});
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].id, b[i].id);
    EXPECT_EQ(a[i].centre, b[i].centre);
    EXPECT_EQ(a[i].more_parts.size(), b[i].more_parts.size());
  }
  g.seed = 8;
  const auto c = generate_block(g, section, 1e9, 13, {});
  EXPECT_TRUE(c.size() != a.size() || c.front().centre != a.front().centre);
}

TEST(Generator, ATenKilometreTunnelIsMadeLazilyInBoundedMemory) {
  WorldConfig c;
  c.length_m = 10000;
  GeneratorConfig g;
  g.seed = 3;
  c.generator = g;
  Obstacle fixed = make_raised_object(default_double_track_section(), {5050.0, 67.0, 0.02, 0.02, 0.1, false});
  fixed.id = 1;
  c.obstacles = {fixed};
  const TunnelWorld w(c);
  EXPECT_EQ(w.cached_blocks(), 0u);
  size_t most = 0, total = 0;
  for (double s = 0; s < 10000; s += 50) {
    const auto r = w.region(s, s - 100, s + 100);
    most = std::max(most, w.cached_blocks());
    total += r->primitive_count() > 0;
  }
  EXPECT_LE(most, 24u);
  EXPECT_GT(total, 190u);
  // Nothing generated lands on the listed obstacle, and the world beyond its length stays empty.
  for (const auto& o : w.obstacles_between(5000, 5100)) {
    if (o.id != 1) {
      EXPECT_FALSE(obstacles_overlap(o, fixed));
    }
  }
  EXPECT_TRUE(w.obstacles_between(10001, 11000).empty());
}

TEST(Scenario, TheShippedScenariosLoad) {
  for (const char* path : {"deploy/config/demo/scenario.yaml", "deploy/config/scenarios/generated_10km.yaml"}) {
    const std::string full = std::string(TG_SOURCE_DIR) + "/" + path;
    EXPECT_NO_THROW(load_scenario(full)) << full;
  }
}

}  // namespace
}  // namespace tg::sim
