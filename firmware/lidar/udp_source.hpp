// A live LiDAR that streams UDP to the head (Ouster; Livox adds its control protocol on top, see
// livox/livox_source.hpp): datagrams from the sockets into a PacketDecoder, frames out, arrival times
// on the PTP clock. A frame still in progress when the sensor falls silent is released after
// silence_ms, so that a vanishing sensor still yields what it sent.
#pragma once

#include <deque>
#include <memory>
#include <string>

#include "firmware/lidar/lidar_source.hpp"
#include "firmware/lidar/packet_decoder.hpp"
#include "firmware/lidar/udp_receiver.hpp"

namespace tg::lidar {

class UdpSource final : public LidarSource {
 public:
  UdpSource(std::string driver, std::unique_ptr<PacketDecoder> decoder, const UdpReceiverConfig& udp, int silence_ms = 300);
  std::optional<LidarFrame> next_frame(int timeout_ms) override;
  SourceCounters counters() const override;
  std::string driver() const override { return driver_; }
  std::string device() const override { return device_; }

 private:
  std::string driver_, device_;
  std::unique_ptr<PacketDecoder> decoder_;
  UdpReceiver receiver_;
  int silence_ms_;
  int64_t last_packet_monotonic_ns_ = 0;
  std::vector<LidarFrame> ready_;
  std::deque<LidarFrame> queue_;
};

}  // namespace tg::lidar
