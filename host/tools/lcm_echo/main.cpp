// tg-lcm-echo: prints tunnelguard messages as JSON lines, one per message, for developers, scripts and
// tests (lcm-spy shows them live; this is for files and pipes). Large arrays (points, image bytes) are
// summarised by their length.
#include <tg/arm_state.hpp>
#include <tg/device_status.hpp>
#include <tg/ego_motion.hpp>
#include <tg/heartbeat.hpp>
#include <tg/obstacle_list.hpp>
#include <tg/odometry.hpp>
#include <tg/risk_decision.hpp>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>
#include <regex>

#include "common/bus.hpp"
#include "common/clock.hpp"
#include "common/process.hpp"
#include "proto/channels.hpp"

namespace {

using namespace tg;
using nlohmann::json;

json to_json(const tg::obstacle& o) {
  return {{"track_id", o.track_id},
          {"class", o.obstacle_class},
          {"risk", o.risk_level},
          {"actuator", o.actuator},
          {"distance_ahead_mm", o.distance_ahead_mm},
          {"clearance_mm", o.clearance_mm},
          {"clearance_inflated_mm", o.clearance_inflated_mm},
          {"centroid_mm", std::vector<int32_t>(o.centroid_mm, o.centroid_mm + 3)},
          {"size_mm", std::vector<int32_t>(o.size_mm, o.size_mm + 3)},
          {"volume_cm3", o.volume_cm3},
          {"points", o.points},
          {"chainage_m", o.chainage_m}};
}

json to_json(const tg::obstacle_list& l) {
  json obs = json::array();
  for (const auto& o : l.obstacles) obs.push_back(to_json(o));
  return {{"timestamp_ns", l.timestamp_ns}, {"cycle", l.cycle}, {"direction", l.direction},
          {"map_points", l.map_points}, {"map_frames", l.map_frames}, {"dropped", l.dropped}, {"obstacles", obs}};
}

json to_json(const tg::risk_decision& r) {
  return {{"timestamp_ns", r.timestamp_ns}, {"cycle", r.cycle}, {"direction", r.direction},
          {"risk_level", r.risk_level}, {"failsafe", r.failsafe}, {"failsafe_reason", r.failsafe_reason},
          {"retraction_mm", std::vector<int32_t>(r.retraction_mm, r.retraction_mm + 4)},
          {"urgent_track_id", r.urgent_track_id}, {"reason", r.reason}};
}

json to_json(const tg::odometry& o) {
  return {{"timestamp_ns", o.timestamp_ns}, {"source", o.source}, {"chainage_m", o.chainage_m},
          {"speed_m_s", o.speed_m_s}, {"direction", o.direction}, {"valid", o.valid}};
}

json to_json(const tg::arm_state& a) {
  return {{"timestamp_ns", a.timestamp_ns}, {"link_ok", a.link_ok}, {"controller_state", a.controller_state},
          {"retraction_mm", std::vector<int32_t>(a.retraction_mm, a.retraction_mm + 4)},
          {"target_retraction_mm", std::vector<int32_t>(a.target_retraction_mm, a.target_retraction_mm + 4)},
          {"acknowledged_sequence", a.acknowledged_sequence}};
}

json to_json(const tg::ego_motion& e) {
  return {{"timestamp_ns", e.timestamp_ns}, {"cycle", e.cycle}, {"status", e.status},
          {"world_from_vehicle", std::vector<double>(e.world_from_vehicle, e.world_from_vehicle + 12)},
          {"score_m", e.score_m}, {"inlier_fraction", e.inlier_fraction}, {"points", e.points},
          {"points_not_finite", e.points_not_finite}, {"keypoints", e.keypoints}, {"iterations", e.iterations},
          {"converged", e.converged}, {"odometry_used", e.odometry_used}, {"keyframe", e.keyframe},
          {"degenerate_axes", e.degenerate_axes}, {"degenerate_count", e.degenerate_count},
          {"min_eigen_ratio", e.min_eigen_ratio}, {"correction_m", e.correction_m}, {"speed_m_s", e.speed_m_s},
          {"map_points", e.map_points}, {"map_frames", e.map_frames}, {"time_ms", e.time_ms}};
}

json to_json(const tg::heartbeat& h) {
  return {{"timestamp_ns", h.timestamp_ns}, {"process", h.process}, {"instance", h.instance}, {"pid", h.pid},
          {"sequence", h.sequence}, {"state", h.state}, {"detail", h.detail},
          {"ptp_port_state", h.ptp_port_state}, {"ptp_offset_ns", h.ptp_offset_ns}};
}

json to_json(const tg::device_status& d) {
  return {{"timestamp_ns", d.timestamp_ns}, {"head_id", d.head_id}, {"kind", d.kind}, {"driver", d.driver},
          {"device", d.device}, {"state", d.state}, {"detail", d.detail}, {"packets", d.packets}, {"lost", d.lost},
          {"reordered", d.reordered}, {"malformed", d.malformed}, {"frames", d.frames}, {"restarts", d.restarts}};
}

int run_echo(int argc, char** argv) {
  CLI::App app{"tg-lcm-echo: print tunnelguard LCM messages as JSON lines"};
  std::string url(kDefaultLcmUrl);
  std::vector<std::string> channels{std::string(channel::kObstacles)};
  int64_t count = 0;
  double seconds = 0;
  app.add_option("--lcm-url", url, "LCM URL");
  app.add_option("--channel", channels,
                 "channels (regular expressions) to print: TG_OBSTACLES, TG_RISK, TG_EGO_MOTION, TG_ODOM, TG_ARM_STATE, "
                 "TG_HEARTBEAT_.*, TG_DEVICE_.*");
  app.add_option("--count", count, "exit after this many messages (0: no limit)");
  app.add_option("--seconds", seconds, "exit after this many seconds (0: no limit)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? process::kExitOk : process::kExitConfig;
  }
  Bus bus(url);
  int64_t printed = 0;
  auto print = [&](const std::string& ch, const json& body) {
    json line{{"channel", ch}, {"message", body}};
    std::cout << line.dump() << "\n" << std::flush;
    if (count > 0 && ++printed >= count) process::request_stop();
  };
  // Each type is subscribed on its own channels only (a message decoded as the wrong type would count
  // as malformed), and only when one of the requested patterns covers them.
  std::vector<std::regex> wanted;
  for (const auto& ch : channels) wanted.emplace_back(ch);
  auto want = [&](const std::string& c) {
    for (const auto& w : wanted)
      if (std::regex_match(c, w)) return true;
    return false;
  };
  auto add = [&]<class Msg>(std::string_view pattern, const std::string& example) {
    const std::string prefix(pattern.substr(0, pattern.find(".*")));
    bool asked = want(example);
    for (const auto& ch : channels) asked = asked || ch.rfind(prefix, 0) == 0;
    if (!asked) return;
    bus.subscribe<Msg>(pattern, [&](const std::string& c, const Msg& m, int64_t) {
      if (want(c)) print(c, to_json(m));
    });
  };
  add.operator()<tg::obstacle_list>(channel::kObstacles, std::string(channel::kObstacles));
  add.operator()<tg::risk_decision>(channel::kRisk, std::string(channel::kRisk));
  add.operator()<tg::ego_motion>(channel::kEgoMotion, std::string(channel::kEgoMotion));
  add.operator()<tg::odometry>(channel::kOdometry, std::string(channel::kOdometry));
  add.operator()<tg::arm_state>(channel::kArmState, std::string(channel::kArmState));
  add.operator()<tg::heartbeat>(channel::kHeartbeatPattern, channel::heartbeat("HOST"));
  add.operator()<tg::device_status>(channel::kDevicePattern, channel::device("HOST"));
  const int64_t end = seconds > 0 ? clock::monotonic_ns() + static_cast<int64_t>(seconds * 1e9) : 0;
  while (!process::stop_requested() && (end == 0 || clock::monotonic_ns() < end)) bus.handle(20);
  return process::kExitOk;
}

}  // namespace

int main(int argc, char** argv) { return tg::process::run("tg-lcm-echo", argc, argv, run_echo); }
