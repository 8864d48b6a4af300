// A simulation scenario: the tunnel, the train's motion and the obstacles, read from a YAML file and
// validated (an unknown obstacle type, a negative size or a malformed entry is a config::Error that
// names the entry and the field). Shared by every simulated source and by the scorer.
#pragma once

#include <string>
#include <vector>

#include "firmware/sim/motion.hpp"
#include "firmware/sim/tunnel_world.hpp"

namespace tg::config {
class Node;
}

namespace tg::sim {

struct Scenario {
  std::string name;
  double length_m = 1000;
  CrossSection section;
  ConstantSpeedMotion motion;  // epoch_ns is set by the caller (shared by every process of a run)
  std::vector<Obstacle> obstacles;
};

Scenario load_scenario(const std::string& path);
Scenario parse_scenario(config::Node& root);

}  // namespace tg::sim
