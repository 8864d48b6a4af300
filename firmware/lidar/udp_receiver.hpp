// UDP receive sockets for the LiDAR drivers: one per port, bound to an address (or joined to a
// multicast group), a large receive buffer so that a frame's burst survives a scheduling hiccup,
// and a poll over all of them with the arrival time of each datagram.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

namespace tg::lidar {

struct UdpReceiverConfig {
  std::string bind_address = "0.0.0.0";  // or a multicast group (224.0.0.0/4), joined on all interfaces
  int receive_buffer_bytes = 8 << 20;
};

class UdpReceiver {
 public:
  // Throws std::runtime_error naming the address and port when a socket cannot be bound.
  UdpReceiver(const UdpReceiverConfig& config, const std::vector<uint16_t>& ports);
  ~UdpReceiver();
  UdpReceiver(const UdpReceiver&) = delete;
  UdpReceiver& operator=(const UdpReceiver&) = delete;

  // arrival_ns: the kernel's receive time stamp (CLOCK_REALTIME, i.e. PTP time), so that a busy
  // process does not add its own latency to the device clock mapping.
  using Handler = std::function<void(uint16_t port, std::span<const uint8_t> payload, uint32_t src_ipv4, uint16_t src_port,
                                     int64_t arrival_ns)>;
  // Waits up to timeout_ms for datagrams and hands each to handler; returns how many were handled.
  int poll(int timeout_ms, const Handler& handler);
  // The socket of a port, for sending (Livox control replies leave from the data socket's peer).
  int fd(uint16_t port) const;
  uint16_t bound_port(size_t index) const { return ports_.at(index); }

 private:
  std::vector<int> fds_;
  std::vector<uint16_t> ports_;
  std::vector<uint8_t> buffer_;
};

}  // namespace tg::lidar
