#include "host/decision/decision_log.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <stdexcept>

namespace tg::decision {
namespace {

int64_t mm(double m) { return std::isfinite(m) ? std::llround(m * 1000.0) : 0; }
double seconds(double s) { return std::isfinite(s) ? std::round(s * 1000.0) / 1000.0 : -1.0; }  // -1: never

}  // namespace

std::string to_json_line(const DecisionRecord& r) {
  nlohmann::json j;
  j["t_ns"] = r.time_ns;
  j["cycle"] = r.cycle;
  j["status"] = r.status;
  j["motion"] = {{"valid", r.motion.valid}, {"chainage_m", r.motion.chainage_m}, {"speed_m_s", r.motion.speed_m_s},
                 {"direction", r.motion.direction}};
  j["curvature_per_m"] = r.curvature_per_m;
  j["reported_retraction_mm"] = r.reported_retraction_mm;
  j["map_points"] = r.map_points;
  j["margin_mm"] = mm(r.margin_m);
  auto& obs = j["obstacles"] = nlohmann::json::array();
  if (r.obstacles) {
    for (size_t i = 0; i < r.obstacles->size(); ++i) {
      const auto& o = (*r.obstacles)[i];
      nlohmann::json e = {{"track_id", o.track_id},
                          {"class", o.obstacle_class},
                          {"direction", o.direction},
                          {"actuator", o.actuator},
                          {"points", o.points},
                          {"risk", o.risk_level},
                          {"distance_ahead_mm", mm(o.distance_ahead_m)},
                          {"clearance_mm", mm(o.clearance_m)},
                          {"clearance_now_mm", mm(o.clearance_now_m)},
                          {"clearance_mean_mm", mm(o.clearance_mean_m)},
                          {"clearance_std_mm", mm(o.clearance_std_m)},
                          {"height_mm", mm(o.height_m)},
                          {"lateral_mm", mm(o.lateral_m)},
                          {"vertical_mm", mm(o.vertical_m)},
                          {"chainage_m", {o.chainage_near_m, o.chainage_far_m}},
                          {"size_mm", {mm(o.box.extent_m[0]), mm(o.box.extent_m[1]), mm(o.box.extent_m[2])}},
                          {"volume_cm3", std::round(o.volume_m3 * 1e7) / 10.0}};
      if (r.command && i < r.command->assessments.size()) {
        const auto& a = r.command->assessments[i];
        e["inflated_clearance_mm"] = mm(a.inflated_clearance_m);
        e["needed_mm"] = a.needed_mm;
        e["time_to_reach_s"] = seconds(a.time_to_reach_s);
        e["time_to_move_s"] = seconds(a.time_to_move_s);
        e["held"] = a.held;
        e["plan_mm"] = a.plan_mm;
        e["clearable"] = a.clearable;
      }
      obs.push_back(std::move(e));
    }
  }
  if (r.command) {
    auto& holds = j["holds"] = nlohmann::json::array();
    for (const auto& h : r.command->holds) {
      holds.push_back({{"track_id", h.track_id}, {"actuator", h.actuator}, {"target_mm", h.target_mm},
                       {"chainage_m", {h.chainage_lo_m, h.chainage_hi_m}}, {"not_before_ns", h.not_before_ns}});
    }
    j["command"] = {{"retraction_mm", r.command->retraction_mm},
                    {"risk", r.command->risk_level},
                    {"urgent", r.command->urgent},
                    {"leading", r.command->leading},
                    {"reason", r.command->reason}};
  }
  return j.dump();
}

DecisionLog::DecisionLog(const std::string& path) : out_(path, std::ios::app), path_(path) {
  if (!out_) throw std::runtime_error("cannot open the decision log " + path + " for appending");
}

bool DecisionLog::write(const DecisionRecord& r) {
  const bool busy = (r.obstacles && !r.obstacles->empty()) || (r.command && !r.command->holds.empty());
  const bool changed = r.command && r.command->retraction_mm != last_retraction_;
  const bool status = r.status != last_status_ || r.status != "ok";
  if (!busy && !changed && !status) {
    ++quiet_;
    return false;
  }
  std::string line = to_json_line(r);
  if (quiet_ > 0) {
    line.pop_back();  // the closing brace: add the count of quiet cycles before this one
    line += ",\"quiet_cycles\":" + std::to_string(quiet_) + "}";
  }
  out_ << line << '\n';
  out_.flush();
  quiet_ = 0;
  if (r.command) last_retraction_ = r.command->retraction_mm;
  last_status_ = r.status;
  ++lines_;
  return true;
}

}  // namespace tg::decision
