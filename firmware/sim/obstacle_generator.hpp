// A seeded random tunnel: obstacles of every requirement class, made block by block along the
// chainage. Each block's obstacles depend only on (seed, block index), so a block can be dropped from
// memory and made again identically, in any order, in any process: this is what keeps a 10 km tunnel
// in bounded memory and lets every process of a run agree on the world.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "firmware/sim/primitives.hpp"

namespace tg::sim {

struct CrossSection;

struct GeneratorConfig {
  uint64_t seed = 1;
  double from_m = 0, to_m = 1e9;  // chainage populated (within the tunnel's length)
  double block_m = 100;
  // Raised objects (bolts, screws, brackets) and special cables on the arch.
  double raised_objects_per_km = 30;
  std::array<double, 2> raised_width_m{0.005, 0.03};
  std::array<double, 2> raised_height_m{0.06, 0.20};
  double round_fraction = 0.5;       // share of bolts / screws (round) among raised objects
  double cables_per_km = 6;
  std::array<double, 2> cable_diameter_m{0.005, 0.05};
  std::array<double, 2> cable_length_m{3, 30};
  std::array<double, 2> cable_sag_m{0.0, 0.03};
  std::array<double, 2> lining_angle_deg{15, 165};  // where on the arch they sit
  // Overhead contact line: catenary frames at a fixed spacing, anchor sections between two of them.
  double catenary_spacing_m = 50;    // 0: none
  double catenary_offset_m = 25;     // chainage of the first frame
  double anchor_sections_per_km = 1;
  // Variable cross-section.
  double niches_per_km = 4;
  double transitions_per_km = 0.5;
  std::array<double, 2> transition_depth_m{0.02, 0.08};
};

// Obstacle ids of generated obstacles: kGeneratedIdBase + block * 1000 + k; explicit ones are below.
inline constexpr int32_t kGeneratedIdBase = 1'000'000'000;

// The obstacles of one block (chainage [block * block_m, (block + 1) * block_m)), none overlapping
// each other or any of the fixed obstacles given.
std::vector<Obstacle> generate_block(const GeneratorConfig& config, const CrossSection& section, double tunnel_length_m,
                                     int64_t block, const std::vector<Obstacle>& fixed);

}  // namespace tg::sim
