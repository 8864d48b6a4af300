// A LiDAR's datagrams in, frames on PTP time out: the seam between the packet transports (live UDP,
// pcap replay) and the sensor-specific decoders (ouster, livox).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "firmware/lidar/lidar_frame.hpp"
#include "firmware/lidar/lidar_source.hpp"

namespace tg::lidar {

class PacketDecoder {
 public:
  virtual ~PacketDecoder() = default;
  // The UDP ports whose datagrams this decoder reads (data, IMU ...).
  virtual std::vector<uint16_t> ports() const = 0;
  // One datagram that arrived on port at arrival_ptp_ns; completed frames are appended to out.
  virtual void add(uint16_t port, std::span<const uint8_t> payload, int64_t arrival_ptp_ns, std::vector<LidarFrame>& out) = 0;
  // Releases a frame in progress (end of a capture, device silent).
  virtual void flush(std::vector<LidarFrame>& out) = 0;
  virtual SourceCounters counters() const = 0;
};

}  // namespace tg::lidar
