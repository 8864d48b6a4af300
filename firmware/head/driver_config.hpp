// Configuration sections of the real drivers (lidar.ouster, lidar.livox, lidar.pcap, camera.*,
// odometry.socketcan/candump, ptp), validated at start like every other key (common/config.hpp).
// Paths are relative to the configuration file.
#pragma once

#include <cstdint>
#include <string>

namespace tg::config {
class Node;
}

namespace tg::head {

struct OusterDriverConfig {
  std::string metadata;                 // sensor metadata JSON
  std::string bind_address = "0.0.0.0";
  int udp_port = 0;                     // 0: the metadata's udp_port_lidar
  int receive_buffer_bytes = 8 << 20;
  std::string clock = "auto";           // auto (from the metadata's timestamp_mode), ptp, free
  int silence_ms = 300;                 // release a frame in progress after this long without packets
};

struct PcapDriverConfig {
  std::string file;
  std::string decoder = "ouster";       // ouster, livox
  std::string metadata;                 // ouster: metadata JSON
  int udp_port = 0;                     // 0: the decoder's default
  std::string pace = "recorded";        // recorded, fast
  double speed = 1.0;
  std::string timestamps = "recorded";  // recorded (capture times), now (replay as if live)
  std::string at_end = "idle";          // idle, loop, exit
  std::string clock = "auto";
};

struct LidarDriverConfigs {
  OusterDriverConfig ouster;
  PcapDriverConfig pcap;
};

// Reads the section of the chosen driver (lidar.<driver>); other drivers' sections are rejected as
// unknown keys, so a config cannot carry settings that silently do nothing.
void parse_lidar_driver(config::Node& lidar, const std::string& driver, LidarDriverConfigs& out);
void resolve_lidar_paths(LidarDriverConfigs& c, const std::string& config_dir);

}  // namespace tg::head
