// A simulation scenario: the tunnel (cross-section, alignment, lining), the train's motion, how its
// odometry errs, and the obstacles (listed, and/or generated from a seed), read from a YAML file and
// validated: an unknown obstacle type, a negative size, overlapping geometry or a malformed entry is
// a config::Error that names the entry and the field, before anything starts. Shared by every
// simulated source, the ground-truth process and the scorer. The format: firmware/sim/README.md.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "firmware/sim/motion.hpp"
#include "firmware/sim/obstacle_generator.hpp"
#include "firmware/sim/odometry_model.hpp"
#include "firmware/sim/tunnel_world.hpp"

namespace tg::config {
class Node;
}

namespace tg::sim {

struct Scenario {
  std::string name;
  double length_m = 1000;
  CrossSection section;
  Alignment alignment;
  LiningModel lining;
  ConstantSpeedMotion motion;  // epoch_ns is set by the caller (shared by every process of a run)
  OdometryErrors odometry;
  std::vector<Obstacle> obstacles;  // the listed ones
  std::optional<GeneratorConfig> generator;

  WorldConfig world_config() const;
};

Scenario load_scenario(const std::string& path);
Scenario parse_scenario(config::Node& root);

}  // namespace tg::sim
