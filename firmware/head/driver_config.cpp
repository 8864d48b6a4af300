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
