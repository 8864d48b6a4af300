#include "firmware/sim/scenario.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <map>
#include <set>

#include "common/config.hpp"
#include "firmware/sim/obstacle_builders.hpp"

namespace tg::sim {
namespace {

constexpr double kDegToRad = M_PI / 180.0;
const config::Range kChainage{-1e6, 1e6, "m"};
const config::Range kAngle{-90, 270, "deg about the arch centre, counter-clockwise from +y"};

Eigen::Vector3d vec3(const std::vector<double>& v) { return {v[0], v[1], v[2]}; }

std::array<double, 2> span(config::Node& n, std::string_view key, config::Range range, std::array<double, 2> fallback) {
  const auto v = n.numbers(key, 2, range, std::vector<double>{fallback[0], fallback[1]});
  if (v[1] < v[0]) {
    throw config::Error(n.key_path(key), std::to_string(v[0]) + ", " + std::to_string(v[1]), "[min, max] with max >= min");
  }
  return {v[0], v[1]};
}

LiningModel parse_lining(std::optional<config::Node> n) {
  LiningModel l;
  // A real lining: a millimetre-scale relief and a construction joint between 12 m lining rings.
  l.roughness_m = 0.0015;
  l.joint_spacing_m = 12.0;
  if (!n) return l;
  l.reflectivity = static_cast<uint8_t>(n->integer("reflectivity", {1, 255}, l.reflectivity));
  l.roughness_m = n->number("roughness_mm", {0, 50, "mm rms"}, l.roughness_m * 1e3) * 1e-3;
  l.roughness_wavelength_m = n->number("roughness_wavelength_m", {0.02, 10, "m"}, l.roughness_wavelength_m);
  l.joint_spacing_m = n->number("joint_spacing_m", {0, 1000, "m (0: no joints)"}, l.joint_spacing_m);
  l.joint_width_m = n->number("joint_width_mm", {1, 200, "mm"}, l.joint_width_m * 1e3) * 1e-3;
  l.joint_depth_m = n->number("joint_depth_mm", {0, 100, "mm"}, l.joint_depth_m * 1e3) * 1e-3;
  l.seed = static_cast<uint64_t>(n->integer("seed", {0, 1e15}, 1));
  n->finish();
  return l;
}

void parse_motion(config::Node& m, ConstantSpeedMotion& motion) {
  motion.start_chainage_m = m.number("start_chainage_m", kChainage, 0.0);
  const bool has_profile = m.has("profile");
  // A profile usually starts from standstill; a constant-speed run at the inspection speed.
  motion.speed_m_s = m.number("speed_kmh", {0, 160, "km/h"}, has_profile ? 0.0 : 5.0) / 3.6;
  motion.direction = m.choice("direction", {"forward", "reverse"}, std::string("forward")) == "forward" ? 1 : -1;
  motion.time_scale = m.number("time_scale", {0.05, 50, "simulated seconds per wall-clock second"}, 1.0);
  std::vector<SpeedStep> steps;
  for (auto& st : m.list("profile", false)) {
    SpeedStep step;
    step.to_m_s = st.number("to_kmh", {-160, 160, "km/h, negative: reverse (end B leads)"}) / 3.6;
    step.accel_m_s2 = st.number("accel_m_s2", {0, 3, "m/s^2 (0: at once)"}, step.accel_m_s2);
    step.hold_s = st.number("hold_s", {0, 1e6, "s"}, 0.0);
    st.finish();
    steps.push_back(step);
  }
  m.finish();
  motion.set_profile(std::move(steps));
}

OdometryErrors parse_odometry(std::optional<config::Node> n) {
  OdometryErrors e;
  if (!n) return e;
  e.scale_error = n->number("scale_error", {-0.2, 0.2, "fraction (0.01: reads 1 % long)"}, e.scale_error);
  e.pulses_per_m = n->number("pulses_per_m", {0, 100000, "pulses per metre (0: not quantised)"}, e.pulses_per_m);
  e.slip_fraction = n->number("slip_fraction", {0, 0.5, "fraction"}, e.slip_fraction);
  e.slip_full_at_m_s2 = n->number("slip_full_at_m_s2", {0.01, 5, "m/s^2"}, e.slip_full_at_m_s2);
  e.speed_window_s = n->number("speed_window_s", {0.01, 5, "s"}, e.speed_window_s);
  n->finish();
  return e;
}

GeneratorConfig parse_generator(config::Node& g) {
  GeneratorConfig c;
  c.seed = static_cast<uint64_t>(g.integer("seed", {0, 1e15}));
  c.from_m = g.number("from_m", {0, 1e6, "m"}, c.from_m);
  c.to_m = g.number("to_m", {0, 1e6, "m"}, 1e6);
  c.block_m = g.number("block_m", {20, 1000, "m"}, c.block_m);
  const config::Range rate{0, 1000, "per km"};
  c.raised_objects_per_km = g.number("raised_objects_per_km", rate, c.raised_objects_per_km);
  c.raised_width_m = span(g, "raised_width_m", {0.001, 0.5, "m"}, c.raised_width_m);
  c.raised_height_m = span(g, "raised_height_m", {0.005, 1, "m"}, c.raised_height_m);
  c.round_fraction = g.number("round_fraction", {0, 1, "fraction"}, c.round_fraction);
  c.cables_per_km = g.number("cables_per_km", rate, c.cables_per_km);
  c.cable_diameter_m = span(g, "cable_diameter_m", {0.002, 0.2, "m"}, c.cable_diameter_m);
  c.cable_length_m = span(g, "cable_length_m", {0.5, 90, "m"}, c.cable_length_m);
  c.cable_sag_m = span(g, "cable_sag_m", {0, 0.3, "m"}, c.cable_sag_m);
  c.lining_angle_deg = span(g, "lining_angle_deg", {-10, 190, "deg"}, c.lining_angle_deg);
  c.catenary_spacing_m = g.number("catenary_spacing_m", {0, 500, "m (0: none)"}, c.catenary_spacing_m);
  if (c.catenary_spacing_m > 0 && c.catenary_spacing_m < 10) {
    throw config::Error(g.key_path("catenary_spacing_m"), std::to_string(c.catenary_spacing_m), "0 or at least 10 m");
  }
  c.catenary_offset_m = g.number("catenary_offset_m", {0, 1e6, "m"}, c.catenary_offset_m);
  c.anchor_sections_per_km = g.number("anchor_sections_per_km", rate, c.anchor_sections_per_km);
  c.niches_per_km = g.number("niches_per_km", rate, c.niches_per_km);
  c.transitions_per_km = g.number("transitions_per_km", rate, c.transitions_per_km);
  c.transition_depth_m = span(g, "transition_depth_m", {0.005, 0.5, "m"}, c.transition_depth_m);
  g.finish();
  if (c.to_m <= c.from_m) throw config::Error(g.key_path("to_m"), std::to_string(c.to_m), "a chainage beyond from_m");
  return c;
}

// The geometry forms an obstacle entry may use, and the type each belongs to ("" = any type).
const std::vector<std::pair<std::string, std::string>>& forms() {
  static const std::vector<std::pair<std::string, std::string>> f{
      {"size_m", ""},          {"shape", ""},           {"bolt", "raised_object"},
      {"along_lining", "cable"}, {"cantilever", "catenary_frame"}, {"anchor", "anchor_section"},
      {"transition", "cross_section_change"}, {"niche", "cross_section_change"}};
  return f;
}

// Reads one obstacle's geometry; returns the key of the form it used (for later messages).
std::string parse_geometry(config::Node& n, const std::string& type, const CrossSection& section, Obstacle& o) {
  std::vector<std::string> present;
  std::string names;
  for (const auto& [key, for_type] : forms()) {
    names += (names.empty() ? "" : ", ") + key;
    if (n.has(key)) present.push_back(key);
  }
  if (present.size() != 1) {
    throw config::Error(n.path(), present.empty() ? "<no geometry>" : present[0] + " and " + present[1],
                        "exactly one geometry: one of " + names);
  }
  const std::string form = present[0];
  for (const auto& [key, for_type] : forms()) {
    if (key == form && !for_type.empty() && for_type != type) {
      throw config::Error(n.key_path(form), type, "type '" + for_type + "' for the '" + form + "' geometry");
    }
  }
  const int32_t id = o.id;
  const uint8_t refl = o.reflectivity;
  if (form == "size_m") {
    const Eigen::Vector3d size = vec3(n.numbers("size_m", 3, {0.001, 50, "m"}));
    if (auto on = n.optional_map("on_lining")) {
      RaisedObjectSpec spec;
      spec.chainage_m = on->number("chainage_m", kChainage);
      spec.angle_deg = on->number("angle_deg", kAngle);
      on->finish();
      spec.along_m = size.x();
      spec.across_m = size.y();
      spec.height_m = size.z();
      o = make_raised_object(section, spec);
    } else {
      o.shape = ObstacleShape::kBox;
      o.half_extent_m = 0.5 * size;
      o.centre = vec3(n.numbers("centre_m", 3, kChainage));
      o.roll_rad = n.number("roll_deg", {-180, 180, "deg"}, 0.0) * kDegToRad;
    }
  } else if (form == "shape") {
    n.choice("shape", {"cylinder"});
    o.shape = ObstacleShape::kCylinder;
    o.p0 = vec3(n.numbers("from_m", 3, kChainage));
    o.p1 = vec3(n.numbers("to_m", 3, kChainage));
    o.radius_m = 0.5 * n.number("diameter_m", {0.001, 5, "m"});
    if ((o.p1 - o.p0).norm() < 1e-3) throw config::Error(n.key_path("to_m"), "same as from_m", "a cylinder axis longer than 1 mm");
  } else if (form == "bolt") {
    auto b = n.map("bolt");
    RaisedObjectSpec spec;
    spec.round = true;
    spec.chainage_m = b.number("chainage_m", kChainage);
    spec.angle_deg = b.number("angle_deg", kAngle);
    spec.across_m = b.number("diameter_m", {0.001, 0.5, "m"});
    spec.height_m = b.number("height_m", {0.001, 1, "m"});
    b.finish();
    o = make_raised_object(section, spec);
  } else if (form == "along_lining") {
    auto c = n.map("along_lining");
    CableSpec spec;
    spec.from_chainage_m = c.number("from_chainage_m", kChainage);
    spec.to_chainage_m = c.number("to_chainage_m", kChainage);
    if (spec.to_chainage_m < spec.from_chainage_m + 0.1) {
      throw config::Error(c.key_path("to_chainage_m"), std::to_string(spec.to_chainage_m), "at least 0.1 m beyond from_chainage_m");
    }
    spec.angle_deg = c.number("angle_deg", kAngle);
    spec.to_angle_deg = c.number("to_angle_deg", kAngle, spec.angle_deg);
    spec.standoff_m = c.number("standoff_m", {0, 0.5, "m"}, spec.standoff_m);
    spec.clip_spacing_m = c.number("clip_spacing_m", {0.1, 20, "m"}, spec.clip_spacing_m);
    spec.sag_m = c.number("sag_m", {0, 0.5, "m"}, spec.sag_m);
    c.finish();
    spec.diameter_m = n.number("diameter_m", {0.001, 0.3, "m"});
    o = make_cable(section, spec);
  } else if (form == "cantilever") {
    auto c = n.map("cantilever");
    CantileverSpec spec;
    spec.chainage_m = c.number("chainage_m", kChainage);
    spec.base_angle_deg = c.number("base_angle_deg", {20, 160, "deg"}, spec.base_angle_deg);
    spec.arm_z_m = c.number("arm_z_m", {4, 9, "m above rail top"}, spec.arm_z_m);
    spec.arm_end_y_m = c.number("arm_end_y_m", {-6, 3, "m"}, spec.arm_end_y_m);
    spec.tube_diameter_m = c.number("tube_diameter_m", {0.01, 0.3, "m"}, spec.tube_diameter_m);
    c.finish();
    o = make_cantilever(section, spec);
  } else if (form == "anchor") {
    auto a = n.map("anchor");
    AnchorSpec spec;
    spec.from_chainage_m = a.number("from_chainage_m", kChainage);
    spec.length_m = a.number("length_m", {2, 200, "m"}, spec.length_m);
    spec.start_y_m = a.number("start_y_m", {-6, 3, "m"}, spec.start_y_m);
    spec.contact_z_m = a.number("contact_z_m", {4, 8, "m"}, spec.contact_z_m);
    spec.messenger_z_m = a.number("messenger_z_m", {4, 8.5, "m"}, spec.messenger_z_m);
    spec.anchor_angle_deg = a.number("anchor_angle_deg", {20, 160, "deg"}, spec.anchor_angle_deg);
    spec.wire_diameter_m = a.number("wire_diameter_m", {0.003, 0.05, "m"}, spec.wire_diameter_m);
    a.finish();
    o = make_anchor_section(section, spec);
  } else if (form == "transition") {
    auto t = n.map("transition");
    TransitionSpec spec;
    spec.from_chainage_m = t.number("from_chainage_m", kChainage);
    spec.ramp_m = t.number("ramp_m", {0, 100, "m (0: a step)"}, spec.ramp_m);
    spec.length_m = t.number("length_m", {0.1, 1000, "m"}, spec.length_m);
    spec.depth_m = t.number("depth_m", {0.001, 1, "m"}, spec.depth_m);
    spec.from_angle_deg = t.number("from_angle_deg", kAngle, spec.from_angle_deg);
    spec.to_angle_deg = t.number("to_angle_deg", kAngle, spec.to_angle_deg);
    t.finish();
    if (spec.to_angle_deg <= spec.from_angle_deg + 1) {
      throw config::Error(t.key_path("to_angle_deg"), std::to_string(spec.to_angle_deg), "at least 1 deg beyond from_angle_deg");
    }
    o = make_transition(section, spec);
  } else {  // niche
    auto t = n.map("niche");
    NicheSpec spec;
    spec.chainage_m = t.number("chainage_m", kChainage);
    spec.length_m = t.number("length_m", {0.1, 50, "m"}, spec.length_m);
    spec.height_m = t.number("height_m", {0.1, 6, "m"}, spec.height_m);
    spec.depth_m = t.number("depth_m", {0.05, 10, "m"}, spec.depth_m);
    spec.bottom_z_m = t.number("bottom_z_m", {-0.2, 6, "m above rail top"}, spec.bottom_z_m);
    spec.left = t.choice("side", {"left", "right"}, std::string("left")) == "left";
    t.finish();
    o = make_niche(section, spec);
  }
  o.id = id;
  if (n.has("reflectivity")) o.reflectivity = refl;
  return form;
}

}  // namespace

WorldConfig Scenario::world_config() const {
  WorldConfig w;
  w.section = section;
  w.alignment = alignment;
  w.lining = lining;
  w.length_m = length_m;
  w.obstacles = obstacles;
  w.generator = generator;
  return w;
}

Scenario parse_scenario(config::Node& root) {
  Scenario s;
  s.name = root.text("name", std::string("unnamed"));
  auto tunnel = root.map("tunnel");
  tunnel.choice("section", {"double_track_default"}, std::string("double_track_default"));
  s.section = default_double_track_section();
  s.length_m = tunnel.number("length_m", {1, 100000, "m"}, 1000.0);
  if (auto a = tunnel.optional_map("alignment")) {
    const double radius = a->number("radius_m", {5000, 1e7, "m (high-speed railway: at least 5000 m)"});
    const bool left = a->choice("turn", {"left", "right"}) == "left";
    a->finish();
    s.alignment = Alignment((left ? 1.0 : -1.0) / radius);
  }
  s.lining = parse_lining(tunnel.optional_map("lining"));
  tunnel.finish();

  if (auto motion = root.optional_map("motion")) {
    parse_motion(*motion, s.motion);
  } else {
    s.motion.speed_m_s = 5.0 / 3.6;
  }
  s.odometry = parse_odometry(root.optional_map("odometry"));
  if (auto g = root.optional_map("generator")) s.generator = parse_generator(*g);

  const auto polygon = section_polygon(s.section);
  std::vector<std::string> form_of;  // "obstacles[i].<form>", per obstacle, for messages
  std::set<int32_t> ids;
  int32_t next_id = 1;
  for (auto& n : root.list("obstacles", false)) {
    Obstacle o;
    o.id = static_cast<int32_t>(n.integer("id", {1, kGeneratedIdBase - 1}, next_id));
    if (!ids.insert(o.id).second) throw config::Error(n.key_path("id"), std::to_string(o.id), "an id used by no other obstacle");
    next_id = o.id + 1;
    const auto& kinds = obstacle_kinds();
    const std::string type = n.choice("type", {kinds[0], kinds[1], kinds[2], kinds[3], kinds[4]});
    o.reflectivity = static_cast<uint8_t>(n.integer("reflectivity", {1, 255}, 150));
    const std::string form = parse_geometry(n, type, s.section, o);
    o.kind = type;
    n.finish();
    if (auto problem = obstacle_problem(o, polygon)) throw config::Error(n.key_path(form), "id " + std::to_string(o.id), "an obstacle inside the tunnel: " + *problem);
    form_of.push_back(n.key_path(form));
    s.obstacles.push_back(std::move(o));
  }
  root.finish();
  for (size_t i = 0; i < s.obstacles.size(); ++i) {
    for (size_t j = 0; j < i; ++j) {
      if (obstacles_overlap(s.obstacles[i], s.obstacles[j])) {
        throw config::Error(form_of[i], "id " + std::to_string(s.obstacles[i].id) + " meets " + form_of[j],
                            "obstacles whose geometry does not intersect");
      }
    }
  }
  return s;
}

Scenario load_scenario(const std::string& path) {
  auto root = config::Node::load_file(path);
  return parse_scenario(root);
}

}  // namespace tg::sim
