#include "host/tools/eval/truth_file.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <stdexcept>

namespace tg::eval {
namespace {

using nlohmann::json;

json vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }
Eigen::Vector3d vec(const json& j) { return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()}; }

const char* shape_name(sim::ObstacleShape s) {
  switch (s) {
    case sim::ObstacleShape::kBox: return "box";
    case sim::ObstacleShape::kCylinder: return "cylinder";
    case sim::ObstacleShape::kArchBand: return "arch_band";
    case sim::ObstacleShape::kRecess: return "recess";
  }
  return "?";
}

json primitive_json(const sim::Primitive& p) {
  json j{{"shape", shape_name(p.shape)}};
  switch (p.shape) {
    case sim::ObstacleShape::kBox:
    case sim::ObstacleShape::kRecess:
      j["centre_m"] = vec(p.centre);
      j["half_extent_m"] = vec(p.half_extent_m);
      j["roll_rad"] = p.roll_rad;
      break;
    case sim::ObstacleShape::kCylinder:
      j["p0_m"] = vec(p.p0);
      j["p1_m"] = vec(p.p1);
      j["radius_m"] = p.radius_m;
      j["caps"] = json::array({p.cap0, p.cap1});
      break;
    case sim::ObstacleShape::kArchBand: {
      const auto& b = p.band;
      j["centre_yz_m"] = json::array({b.centre.x(), b.centre.y()});
      j["lining_radius_m"] = b.lining_radius_m;
      j["angles_rad"] = json::array({b.start_rad, b.end_rad});
      j["chainage_m"] = json::array({b.s_start_m, b.s_end_m});
      j["depth_m"] = json::array({b.depth_start_m, b.depth_end_m});
      j["faces"] = json::array({b.face_at_start, b.face_at_end});
      break;
    }
  }
  return j;
}

sim::Primitive primitive_from(const json& j) {
  sim::Primitive p;
  const std::string shape = j.at("shape");
  if (shape == "box" || shape == "recess") {
    p.shape = shape == "box" ? sim::ObstacleShape::kBox : sim::ObstacleShape::kRecess;
    p.centre = vec(j.at("centre_m"));
    p.half_extent_m = vec(j.at("half_extent_m"));
    p.roll_rad = j.at("roll_rad");
  } else if (shape == "cylinder") {
    p.shape = sim::ObstacleShape::kCylinder;
    p.p0 = vec(j.at("p0_m"));
    p.p1 = vec(j.at("p1_m"));
    p.radius_m = j.at("radius_m");
    p.cap0 = j.at("caps").at(0);
    p.cap1 = j.at("caps").at(1);
  } else if (shape == "arch_band") {
    p.shape = sim::ObstacleShape::kArchBand;
    auto& b = p.band;
    b.centre = {j.at("centre_yz_m").at(0).get<double>(), j.at("centre_yz_m").at(1).get<double>()};
    b.lining_radius_m = j.at("lining_radius_m");
    b.start_rad = j.at("angles_rad").at(0);
    b.end_rad = j.at("angles_rad").at(1);
    b.s_start_m = j.at("chainage_m").at(0);
    b.s_end_m = j.at("chainage_m").at(1);
    b.depth_start_m = j.at("depth_m").at(0);
    b.depth_end_m = j.at("depth_m").at(1);
    b.face_at_start = j.at("faces").at(0);
    b.face_at_end = j.at("faces").at(1);
  } else {
    throw std::runtime_error("unknown primitive shape '" + shape + "'");
  }
  return p;
}

}  // namespace

sim::ConstantSpeedMotion TruthHeader::motion() const {
  sim::ConstantSpeedMotion m;
  m.epoch_ns = epoch_ns;
  m.start_chainage_m = start_chainage_m;
  m.speed_m_s = speed_m_s;
  m.direction = direction;
  m.time_scale = time_scale;
  m.set_profile(profile);
  return m;
}

TruthHeader make_header(const TruthModel& model, const std::string& scenario, double rate_hz) {
  const auto& motion = model.motion();
  const auto& envelope = model.envelope();
  TruthHeader h;
  h.scenario = scenario;
  h.epoch_ns = motion.epoch_ns;
  h.time_scale = motion.time_scale;
  h.curvature_per_m = model.world().alignment().curvature_per_m();
  h.start_chainage_m = motion.start_chainage_m;
  h.speed_m_s = motion.speed_m_s;
  h.direction = motion.direction;
  h.profile = motion.profile();
  h.zone_near_m = envelope.zone_near_m;
  h.zone_far_m = envelope.zone_far_m;
  h.margin_m = envelope.margin_m;
  h.arm_front_x_m = envelope.arm_front_x_m;
  h.arm_rear_x_m = envelope.arm_rear_x_m;
  h.width_min_deg = model.width_min_deg();
  h.width_max_deg = model.width_max_deg();
  h.width_arc_m = model.width_arc_m();
  h.rate_hz = rate_hz;
  return h;
}

json header_json(const TruthHeader& h) {
  json profile = json::array();
  for (const auto& s : h.profile) profile.push_back({{"to_m_s", s.to_m_s}, {"accel_m_s2", s.accel_m_s2}, {"hold_s", s.hold_s}});
  return {{"type", "header"},
          {"scenario", h.scenario},
          {"epoch_ns", h.epoch_ns},
          {"time_scale", h.time_scale},
          {"curvature_per_m", h.curvature_per_m},
          {"motion", {{"start_chainage_m", h.start_chainage_m}, {"speed_m_s", h.speed_m_s}, {"direction", h.direction}, {"profile", profile}}},
          {"envelope",
           {{"zone_ahead_m", {h.zone_near_m, h.zone_far_m}},
            {"margin_m", h.margin_m},
            {"arm_x_extent_m", {h.arm_rear_x_m, h.arm_front_x_m}},
            {"detection_width_deg", {h.width_min_deg, h.width_max_deg}},
            {"detection_width_arc_m", h.width_arc_m}}},
          {"rate_hz", h.rate_hz}};
}

json obstacle_json(const TruthObstacle& o) {
  json parts = json::array();
  for (const auto& p : o.parts) parts.push_back(primitive_json(p));
  return {{"type", "obstacle"},
          {"id", o.id},
          {"kind", o.kind},
          {"class", o.obstacle_class},
          {"chainage_span_m", {o.s_min_m, o.s_max_m}},
          {"centroid_m", vec(o.centroid_m)},
          {"size_m", vec(o.size_m)},
          {"volume_m3", o.volume_m3},
          {"protrusion_m", o.protrusion_m},
          {"width_m", o.width_m},
          {"clearance_working_m", o.clearance_working_m},
          {"actuator_working", o.actuator_working},
          {"angles_deg", {o.angle_min_deg, o.angle_max_deg}},
          {"in_detection_width", o.in_detection_width},
          {"compact", o.compact},
          {"recess", o.recess},
          {"parts", parts}};
}

json sample_json(const TruthSample& s) {
  json obs = json::array();
  for (const auto& o : s.obstacles) {
    obs.push_back({{"id", o.id},
                   {"distance_ahead_m", o.distance_ahead_m},
                   {"threat_ahead_m", std::isfinite(o.threat_ahead_m) ? json(o.threat_ahead_m) : json(nullptr)},
                   {"in_zone", o.in_zone},
                   {"clearance_zone_m", o.clearance_zone_m},
                   {"clearance_zone_now_m", o.clearance_zone_now_m},
                   {"at_arm", o.at_arm},
                   {"clearance_arm_m", o.clearance_arm_m},
                   {"actuator", o.actuator},
                   {"centroid_vehicle_m", vec(o.centroid_vehicle_m)}});
  }
  return {{"type", "sample"},
          {"t_ns", s.t_ns},
          {"chainage_m", s.chainage_m},
          {"velocity_m_s", s.velocity_m_s},
          {"direction", s.direction},
          {"retraction_mm", s.retraction_mm},
          {"arm_known", s.arm_known},
          {"obstacles", obs}};
}

TruthRecord read_truth_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read the truth file " + path);
  TruthRecord r;
  std::string line;
  int number = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    try {
      const json j = json::parse(line);
      const std::string type = j.at("type");
      if (type == "header") {
        auto& h = r.header;
        h.scenario = j.at("scenario");
        h.epoch_ns = j.at("epoch_ns");
        h.time_scale = j.at("time_scale");
        h.curvature_per_m = j.at("curvature_per_m");
        const auto& m = j.at("motion");
        h.start_chainage_m = m.at("start_chainage_m");
        h.speed_m_s = m.at("speed_m_s");
        h.direction = m.at("direction");
        for (const auto& s : m.at("profile")) h.profile.push_back({s.at("to_m_s"), s.at("accel_m_s2"), s.at("hold_s")});
        const auto& e = j.at("envelope");
        h.zone_near_m = e.at("zone_ahead_m").at(0);
        h.zone_far_m = e.at("zone_ahead_m").at(1);
        h.margin_m = e.at("margin_m");
        h.arm_rear_x_m = e.at("arm_x_extent_m").at(0);
        h.arm_front_x_m = e.at("arm_x_extent_m").at(1);
        h.width_min_deg = e.at("detection_width_deg").at(0);
        h.width_max_deg = e.at("detection_width_deg").at(1);
        h.width_arc_m = e.at("detection_width_arc_m");
        h.rate_hz = j.at("rate_hz");
        header = true;
      } else if (type == "obstacle") {
        TruthObstacle o;
        o.id = j.at("id");
        o.kind = j.at("kind");
        o.obstacle_class = j.at("class");
        o.s_min_m = j.at("chainage_span_m").at(0);
        o.s_max_m = j.at("chainage_span_m").at(1);
        o.centroid_m = vec(j.at("centroid_m"));
        o.size_m = vec(j.at("size_m"));
        o.volume_m3 = j.at("volume_m3");
        o.protrusion_m = j.at("protrusion_m");
        o.width_m = j.at("width_m");
        o.clearance_working_m = j.at("clearance_working_m");
        o.actuator_working = j.at("actuator_working");
        o.angle_min_deg = j.at("angles_deg").at(0);
        o.angle_max_deg = j.at("angles_deg").at(1);
        o.in_detection_width = j.at("in_detection_width");
        o.compact = j.at("compact");
        o.recess = j.at("recess");
        for (const auto& p : j.at("parts")) o.parts.push_back(primitive_from(p));
        r.obstacles[o.id] = std::move(o);
      } else if (type == "sample") {
        TruthSample s;
        s.t_ns = j.at("t_ns");
        s.chainage_m = j.at("chainage_m");
        s.velocity_m_s = j.at("velocity_m_s");
        s.direction = j.at("direction");
        s.retraction_mm = j.at("retraction_mm");
        s.arm_known = j.at("arm_known");
        for (const auto& o : j.at("obstacles")) {
          ObstacleState st;
          st.id = o.at("id");
          st.distance_ahead_m = o.at("distance_ahead_m");
          st.threat_ahead_m = o.at("threat_ahead_m").is_null() ? INFINITY : o.at("threat_ahead_m").get<double>();
          st.in_zone = o.at("in_zone");
          st.clearance_zone_m = o.at("clearance_zone_m");
          st.clearance_zone_now_m = o.at("clearance_zone_now_m");
          st.at_arm = o.at("at_arm");
          st.clearance_arm_m = o.at("clearance_arm_m");
          st.actuator = o.at("actuator");
          st.centroid_vehicle_m = vec(o.at("centroid_vehicle_m"));
          s.obstacles.push_back(st);
        }
        r.samples.push_back(std::move(s));
      } else if (type == "end") {
        r.ended = true;
      } else {
        throw std::runtime_error("unknown line type '" + type + "'");
      }
    } catch (const std::exception& e) {
      throw std::runtime_error(path + ":" + std::to_string(number) + ": " + e.what());
    }
  }
  if (!header) throw std::runtime_error(path + ": no header line (is this a tg-sim-truth file?)");
  std::stable_sort(r.samples.begin(), r.samples.end(), [](const TruthSample& a, const TruthSample& b) { return a.t_ns < b.t_ns; });
  return r;
}

tg::sim_truth to_message(const TruthSample& s, const std::map<int32_t, int8_t>& class_of) {
  auto mm = [](double m) { return static_cast<int32_t>(std::lround(std::clamp(m, -2e6, 2e6) * 1000.0)); };
  tg::sim_truth m{};
  m.timestamp_ns = s.t_ns;
  m.chainage_m = s.chainage_m;
  m.velocity_m_s = s.velocity_m_s;
  m.direction = static_cast<int8_t>(s.direction);
  for (int a = 0; a < 4; ++a) m.retraction_mm[a] = s.retraction_mm[static_cast<size_t>(a)];
  m.arm_known = s.arm_known;
  std::vector<const ObstacleState*> order;
  for (const auto& o : s.obstacles) order.push_back(&o);
  std::sort(order.begin(), order.end(), [](const ObstacleState* a, const ObstacleState* b) {
    return std::abs(a->distance_ahead_m) < std::abs(b->distance_ahead_m);
  });
  const size_t n = std::min<size_t>(order.size(), tg::sim_truth::MAX_OBSTACLES);
  m.dropped = static_cast<int32_t>(order.size() - n);
  m.nobstacles = static_cast<int32_t>(n);
  for (size_t i = 0; i < n; ++i) {
    const ObstacleState& o = *order[i];
    tg::sim_truth_obstacle t{};
    t.id = o.id;
    const auto c = class_of.find(o.id);
    t.obstacle_class = c == class_of.end() ? 0 : c->second;
    t.distance_ahead_mm = mm(o.distance_ahead_m);
    t.threat_ahead_mm = std::isfinite(o.threat_ahead_m) ? mm(o.threat_ahead_m) : std::numeric_limits<int32_t>::max();
    t.in_zone = o.in_zone;
    t.clearance_zone_mm = mm(o.clearance_zone_m);
    t.clearance_zone_now_mm = mm(o.clearance_zone_now_m);
    t.at_arm = o.at_arm;
    t.clearance_arm_mm = mm(o.clearance_arm_m);
    t.actuator = static_cast<int8_t>(o.actuator);
    for (int k = 0; k < 3; ++k) t.centroid_mm[k] = mm(o.centroid_vehicle_m[k]);
    m.obstacles.push_back(t);
  }
  return m;
}

}  // namespace tg::eval
