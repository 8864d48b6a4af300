#include "firmware/sim/scenario.hpp"

#include <Eigen/Geometry>

#include <cmath>

#include "common/config.hpp"

namespace tg::sim {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

Eigen::Vector3d vec3(const std::vector<double>& v) { return {v[0], v[1], v[2]}; }

// Places a box standing on the arch: centred at the given angle on the lining, its local z axis
// pointing from the lining towards the tunnel centre, so that it protrudes by size z.
void place_on_lining(config::Node& n, const CrossSection& section, Obstacle& o) {
  const double chainage = n.number("chainage_m", {-1e6, 1e6, "m"});
  const double angle_deg = n.number("angle_deg", {-90, 270, "deg, counter-clockwise from +y about the arch centre"});
  n.finish();
  if (section.arcs.empty()) throw config::Error(n.path(), "on_lining", "a cross-section with an arch");
  const auto& arc = section.arcs.front();
  const double a = angle_deg * kDegToRad;
  const Eigen::Vector2d radial(std::cos(a), std::sin(a));  // outward, towards the lining
  // Centre half the protrusion inside the lining surface.
  const Eigen::Vector2d yz = arc.centre + (arc.radius_m - o.half_extent_m.z()) * radial;
  o.centre = {chainage, yz.x(), yz.y()};
  // Roll about x so that the box's +z points inwards: Rx(roll) maps (0,0,1) to (0, -sin r, cos r),
  // which must equal -radial.
  o.roll_rad = std::atan2(radial.x(), -radial.y());
}

}  // namespace

Scenario parse_scenario(config::Node& root) {
  Scenario s;
  s.name = root.text("name", std::string("unnamed"));
  auto tunnel = root.map("tunnel");
  tunnel.choice("section", {"double_track_default"}, std::string("double_track_default"));
  s.section = default_double_track_section();
  s.length_m = tunnel.number("length_m", {1, 100000, "m"}, 1000.0);
  tunnel.finish();

  auto motion = root.map("motion");
  s.motion.start_chainage_m = motion.number("start_chainage_m", {-1e6, 1e6, "m"}, 0.0);
  s.motion.speed_m_s = motion.number("speed_kmh", {0, 160, "km/h"}, 5.0) / 3.6;
  s.motion.direction = motion.choice("direction", {"forward", "reverse"}, std::string("forward")) == "forward" ? 1 : -1;
  motion.finish();

  int32_t next_id = 1;
  for (auto& n : root.list("obstacles", false)) {
    Obstacle o;
    o.id = static_cast<int32_t>(n.integer("id", {1, 1e9}, next_id));
    next_id = o.id + 1;
    o.kind = n.choice("type", {"raised_object", "cable", "anchor_section", "catenary_frame", "cross_section_change"});
    const std::string shape = n.choice("shape", {"box", "cylinder"}, std::string("box"));
    o.reflectivity = static_cast<uint8_t>(n.integer("reflectivity", {1, 255}, 150));
    if (shape == "box") {
      o.shape = ObstacleShape::kBox;
      o.half_extent_m = 0.5 * vec3(n.numbers("size_m", 3, {0.001, 50, "m"}));
      if (auto on = n.optional_map("on_lining")) {
        place_on_lining(*on, s.section, o);
      } else {
        o.centre = vec3(n.numbers("centre_m", 3, {-1e6, 1e6, "m"}));
        o.roll_rad = n.number("roll_deg", {-180, 180, "deg"}, 0.0) * kDegToRad;
      }
    } else {
      o.shape = ObstacleShape::kCylinder;
      o.p0 = vec3(n.numbers("from_m", 3, {-1e6, 1e6, "m"}));
      o.p1 = vec3(n.numbers("to_m", 3, {-1e6, 1e6, "m"}));
      o.radius_m = 0.5 * n.number("diameter_m", {0.001, 5, "m"});
      if ((o.p1 - o.p0).norm() < 1e-3) throw config::Error(n.key_path("to_m"), "same as from_m", "a cylinder axis longer than 1 mm");
    }
    n.finish();
    s.obstacles.push_back(o);
  }
  root.finish();
  return s;
}

Scenario load_scenario(const std::string& path) {
  auto root = config::Node::load_file(path);
  return parse_scenario(root);
}

}  // namespace tg::sim
