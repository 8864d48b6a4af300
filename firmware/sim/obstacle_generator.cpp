#include "firmware/sim/obstacle_generator.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "firmware/sim/noise.hpp"
#include "firmware/sim/obstacle_builders.hpp"
#include "firmware/sim/tunnel_world.hpp"

namespace tg::sim {
namespace {

class Draw {
 public:
  explicit Draw(uint64_t seed) : rng_(seed) {}
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  double uniform(const std::array<double, 2>& r) { return uniform(r[0], r[1]); }
  bool chance(double p) { return uniform(0.0, 1.0) < p; }
  int poisson(double mean) { return mean > 0 ? std::poisson_distribution<int>(mean)(rng_) : 0; }

 private:
  std::mt19937_64 rng_;
};

}  // namespace

std::vector<Obstacle> generate_block(const GeneratorConfig& c, const CrossSection& section, double tunnel_length_m,
                                     int64_t block, const std::vector<Obstacle>& fixed) {
  std::vector<Obstacle> out;
  const double b0 = std::max(static_cast<double>(block) * c.block_m, c.from_m);
  const double b1 = std::min({static_cast<double>(block + 1) * c.block_m, c.to_m, tunnel_length_m});
  if (b1 - b0 < 1.0) return out;
  const double km = (b1 - b0) / 1000.0;
  Draw draw(mix64(c.seed ^ mix64(static_cast<uint64_t>(block) + 0x51ed27ull)));
  int32_t next = kGeneratedIdBase + static_cast<int32_t>(block) * 1000;

  auto free_of_overlap = [&](const Obstacle& o) {
    for (const auto& f : fixed)
      if (obstacles_overlap(o, f)) return false;
    for (const auto& p : out)
      if (obstacles_overlap(o, p)) return false;
    return true;
  };
  // Up to 10 draws for a place that overlaps nothing; a crowded block simply holds fewer obstacles.
  auto place = [&](auto make) {
    for (int attempt = 0; attempt < 10; ++attempt) {
      Obstacle o = make();
      if (o.s_min() < b0 || o.s_max() >= b1 || !free_of_overlap(o)) continue;
      o.id = next++;
      out.push_back(std::move(o));
      return;
    }
  };

  // Catenary frames at their fixed spacing, then anchor sections between two frames.
  std::vector<double> frames;
  if (c.catenary_spacing_m > 0) {
    const double first = c.catenary_offset_m + std::ceil((b0 - c.catenary_offset_m) / c.catenary_spacing_m) * c.catenary_spacing_m;
    for (double s = first; s < b1; s += c.catenary_spacing_m) frames.push_back(s);
  }
  for (double s : frames) {
    place([&] {
      CantileverSpec spec;
      spec.chainage_m = s;
      spec.base_angle_deg += draw.uniform(-1.0, 1.0);
      spec.arm_z_m = draw.uniform(6.5, 6.7);
      return make_cantilever(section, spec);
    });
  }
  for (int i = 0, n = draw.poisson(c.anchor_sections_per_km * km); i < n; ++i) {
    place([&] {
      AnchorSpec spec;
      if (!frames.empty()) {
        const double frame = frames[static_cast<size_t>(draw.uniform(0.0, static_cast<double>(frames.size()) - 1e-9))];
        spec.from_chainage_m = frame + 2.0;
        spec.length_m = std::min(c.catenary_spacing_m - 5.0, draw.uniform(20.0, 40.0));
      } else {
        spec.length_m = draw.uniform(20.0, 40.0);
        spec.from_chainage_m = draw.uniform(b0, std::max(b0, b1 - spec.length_m - 1.0));
      }
      spec.anchor_angle_deg = draw.uniform(44.0, 52.0);
      return make_anchor_section(section, spec);
    });
  }
  for (int i = 0, n = draw.poisson(c.transitions_per_km * km); i < n; ++i) {
    place([&] {
      TransitionSpec spec;
      spec.ramp_m = draw.uniform(1.0, 3.0);
      spec.length_m = draw.uniform(4.0, 15.0);
      spec.depth_m = draw.uniform(c.transition_depth_m);
      spec.from_angle_deg = draw.uniform(30.0, 60.0);
      spec.to_angle_deg = draw.uniform(80.0, 120.0);
      spec.from_chainage_m = draw.uniform(b0, std::max(b0, b1 - 2 * spec.ramp_m - spec.length_m - 0.5));
      return make_transition(section, spec);
    });
  }
  for (int i = 0, n = draw.poisson(c.niches_per_km * km); i < n; ++i) {
    place([&] {
      NicheSpec spec;
      spec.left = draw.chance(0.5);
      spec.chainage_m = draw.uniform(b0 + 2.0, b1 - 2.0);
      return make_niche(section, spec);
    });
  }
  for (int i = 0, n = draw.poisson(c.cables_per_km * km); i < n; ++i) {
    place([&] {
      CableSpec spec;
      const double len = std::min(draw.uniform(c.cable_length_m), b1 - b0 - 1.0);
      spec.from_chainage_m = draw.uniform(b0, b1 - len - 0.5);
      spec.to_chainage_m = spec.from_chainage_m + len;
      spec.angle_deg = draw.uniform(c.lining_angle_deg);
      spec.to_angle_deg = spec.angle_deg + draw.uniform(-3.0, 3.0);
      spec.diameter_m = draw.uniform(c.cable_diameter_m);
      spec.sag_m = draw.uniform(c.cable_sag_m);
      return make_cable(section, spec);
    });
  }
  for (int i = 0, n = draw.poisson(c.raised_objects_per_km * km); i < n; ++i) {
    place([&] {
      RaisedObjectSpec spec;
      spec.chainage_m = draw.uniform(b0 + 0.5, b1 - 0.5);
      spec.angle_deg = draw.uniform(c.lining_angle_deg);
      spec.round = draw.chance(c.round_fraction);
      spec.across_m = draw.uniform(c.raised_width_m);
      spec.along_m = spec.round ? spec.across_m : draw.uniform(spec.across_m, 3.0 * spec.across_m);
      spec.height_m = draw.uniform(c.raised_height_m);
      return make_raised_object(section, spec);
    });
  }
  std::sort(out.begin(), out.end(), [](const Obstacle& a, const Obstacle& b) { return a.s_min() < b.s_min(); });
  return out;
}

}  // namespace tg::sim
