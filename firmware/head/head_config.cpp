#include "firmware/head/head_config.hpp"

#include <filesystem>
#include <regex>

#include "common/bus.hpp"
#include "common/config.hpp"
#include "common/pose.hpp"

namespace tg::head {
namespace {

Eigen::Isometry3d parse_mount(config::Node& n) {
  const auto xyz = n.numbers("xyz_m", 3, {-50, 50, "m"});
  const auto rpy = n.numbers("rpy_deg", 3, {-360, 360, "deg"});
  n.finish();
  return pose::from_xyz_rpy({xyz[0], xyz[1], xyz[2]}, {rpy[0], rpy[1], rpy[2]});
}

}  // namespace

HeadConfig parse_head_config(config::Node& root) {
  HeadConfig c;
  c.head_id = root.text("head_id");
  if (!std::regex_match(c.head_id, std::regex("[A-Z][A-Z0-9]{0,7}"))) {
    throw config::Error(root.key_path("head_id"), c.head_id, "1-8 upper-case letters or digits starting with a letter, e.g. F1");
  }
  c.lcm_url = root.text("lcm_url", std::string(kDefaultLcmUrl));
  c.log_level = root.choice("log_level", {"trace", "debug", "info", "warn", "error"}, std::string("info"));
  c.scenario_path = root.text("scenario", std::string());
  c.heartbeat_hz = root.number("heartbeat_hz", {1, 100, "Hz"}, 10.0);

  auto lidar = root.map("lidar");
  c.lidar.driver = lidar.choice("driver", {"sim", "ouster", "livox", "pcap"});
  auto mount = lidar.map("mount");
  c.lidar.vehicle_from_lidar = parse_mount(mount);
  if (auto sim = lidar.optional_map("sim")) c.lidar.sim = sim::parse_sim_lidar_config(*sim);
  parse_lidar_driver(lidar, c.lidar.driver, c.lidar.drivers);
  lidar.finish();

  if (auto cam = root.optional_map("camera")) parse_camera(*cam, c.camera);
  if (auto ptp = root.optional_map("ptp")) {
    c.ptp.emplace();
    parse_ptp(*ptp, *c.ptp);
  }

  if (auto odom = root.optional_map("odometry")) {
    c.odometry.driver = odom->choice("driver", {"none", "sim", "socketcan", "candump"}, std::string("none"));
    c.odometry.rate_hz = odom->number("rate_hz", {1, 1000, "Hz"}, c.odometry.rate_hz);
    if (c.odometry.driver == "socketcan" || c.odometry.driver == "candump") parse_can_odometry(*odom, c.odometry.driver, c.odometry.can);
    odom->finish();
  } else {
    c.odometry.driver = "none";
  }
  root.finish();

  const bool needs_world = c.lidar.driver == "sim" || c.odometry.driver == "sim" || c.camera.driver == "sim";
  if (needs_world && c.scenario_path.empty()) {
    throw config::Error(root.key_path("scenario"), "<missing>", "the path of a scenario file (a driver is 'sim')");
  }
  return c;
}

HeadConfig load_head_config(const std::string& path) {
  auto root = config::Node::load_file(path);
  HeadConfig c = parse_head_config(root);
  // Driver files (metadata, captures) are relative to the configuration file too.
  resolve_lidar_paths(c.lidar.drivers, std::filesystem::path(path).parent_path().string());
  resolve_can_paths(c.odometry.can, std::filesystem::path(path).parent_path().string());
  // A relative scenario path is relative to the configuration file, so a config folder moves whole.
  if (!c.scenario_path.empty() && c.scenario_path.front() != '/') {
    c.scenario_path = (std::filesystem::path(path).parent_path() / c.scenario_path).lexically_normal().string();
  }
  return c;
}

}  // namespace tg::head
