#include "firmware/head/driver_config.hpp"

#include <filesystem>

#include "common/config.hpp"

namespace tg::head {
namespace {

std::string resolve(const std::string& path, const std::string& dir) {
  if (path.empty() || path.front() == '/') return path;
  return (std::filesystem::path(dir) / path).lexically_normal().string();
}

}  // namespace

void parse_lidar_driver(config::Node& lidar, const std::string& driver, LidarDriverConfigs& out) {
  if (driver == "ouster") {
    auto n = lidar.map("ouster");
    auto& c = out.ouster;
    c.metadata = n.text("metadata");
    c.bind_address = n.text("bind_address", c.bind_address);
    c.udp_port = static_cast<int>(n.integer("udp_port", {0, 65535}, 0));
    c.receive_buffer_bytes = static_cast<int>(n.integer("receive_buffer_bytes", {65536, 256 << 20, "B"}, c.receive_buffer_bytes));
    c.clock = n.choice("clock", {"auto", "ptp", "free"}, c.clock);
    c.silence_ms = static_cast<int>(n.integer("silence_ms", {20, 10000, "ms"}, c.silence_ms));
    n.finish();
  } else if (driver == "livox") {
    auto n = lidar.map("livox");
    auto& c = out.livox;
    c.broadcast_code = n.text("broadcast_code", c.broadcast_code);
    if (c.broadcast_code.size() > 15) throw config::Error(n.key_path("broadcast_code"), c.broadcast_code, "at most 15 characters");
    c.device_ip = n.text("device_ip", c.device_ip);
    c.host_ip = n.text("host_ip", c.host_ip);
    c.bind_address = n.text("bind_address", c.bind_address);
    if (auto ports = n.optional_map("ports")) {
      c.broadcast_port = static_cast<int>(ports->integer("broadcast", {0, 65535}, c.broadcast_port));
      c.device_command_port = static_cast<int>(ports->integer("device_command", {1, 65535}, c.device_command_port));
      c.command_port = static_cast<int>(ports->integer("command", {0, 65535}, c.command_port));
      c.data_port = static_cast<int>(ports->integer("data", {0, 65535}, c.data_port));
      c.imu_port = static_cast<int>(ports->integer("imu", {0, 65535}, c.imu_port));
      ports->finish();
    }
    c.return_mode = n.choice("return_mode", {"first", "strongest", "dual"}, c.return_mode);
    c.imu_rate_hz = static_cast<int>(n.integer("imu_rate_hz", {0, 200, "Hz"}, c.imu_rate_hz));
    if (c.imu_rate_hz != 0 && c.imu_rate_hz != 200) {
      throw config::Error(n.key_path("imu_rate_hz"), std::to_string(c.imu_rate_hz), "0 or 200 (the rates a Livox IMU has)");
    }
    c.timestamp = n.choice("timestamp", {"auto", "none", "ptp", "pps_gps", "pps"}, c.timestamp);
    c.drop_noise = n.choice("drop_noise", {"high", "moderate", "none"}, c.drop_noise);
    c.frame_period_ms = static_cast<int>(n.integer("frame_period_ms", {10, 1000, "ms"}, c.frame_period_ms));
    c.firing_rate_hz = n.number("firing_rate_hz", {1000, 2'000'000, "Hz"}, c.firing_rate_hz);
    c.heartbeat_ms = static_cast<int>(n.integer("heartbeat_ms", {100, 2000, "ms"}, c.heartbeat_ms));
    c.lost_after_ms = static_cast<int>(n.integer("lost_after_ms", {200, 60000, "ms"}, c.lost_after_ms));
    c.receive_buffer_bytes = static_cast<int>(n.integer("receive_buffer_bytes", {65536, 256 << 20, "B"}, c.receive_buffer_bytes));
    if (auto e = n.optional_map("extrinsic")) {
      c.check_extrinsic = true;
      const auto rpy = e->numbers("rpy_deg", 3, {-360, 360, "deg"});
      const auto xyz = e->numbers("xyz_mm", 3, {-1e6, 1e6, "mm"});
      for (int i = 0; i < 3; ++i) {
        c.extrinsic_rpy_deg[i] = rpy[static_cast<size_t>(i)];
        c.extrinsic_xyz_mm[i] = xyz[static_cast<size_t>(i)];
      }
      e->finish();
    }
    n.finish();
  } else if (driver == "pcap") {
    auto n = lidar.map("pcap");
    auto& c = out.pcap;
    c.file = n.text("file");
    c.decoder = n.choice("decoder", {"ouster", "livox"}, c.decoder);
    c.metadata = n.text("metadata", std::string());
    if (c.decoder == "ouster" && c.metadata.empty()) {
      throw config::Error(n.key_path("metadata"), "<missing>", "the Ouster metadata JSON of the capture (decoder is ouster)");
    }
    c.udp_port = static_cast<int>(n.integer("udp_port", {0, 65535}, 0));
    c.pace = n.choice("pace", {"recorded", "fast"}, c.pace);
    c.speed = n.number("speed", {0.01, 100, "x"}, c.speed);
    c.timestamps = n.choice("timestamps", {"recorded", "now"}, c.timestamps);
    c.at_end = n.choice("at_end", {"idle", "loop", "exit"}, c.at_end);
    c.clock = n.choice("clock", {"auto", "ptp", "free"}, c.clock);
    n.finish();
  }
}

void resolve_lidar_paths(LidarDriverConfigs& c, const std::string& dir) {
  c.ouster.metadata = resolve(c.ouster.metadata, dir);
  c.pcap.file = resolve(c.pcap.file, dir);
  c.pcap.metadata = resolve(c.pcap.metadata, dir);
}

}  // namespace tg::head
