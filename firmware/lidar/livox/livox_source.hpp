// The "livox" LiDAR driver (Livox SDK v1 protocol, Horizon): discovery by broadcast (or a configured
// address), handshake telling the device where to send data, device information, extrinsic
// read-back, return mode, IMU rate, start sampling, heartbeat every second; points through
// LivoxDecoder. A device that stops answering heartbeats and sending data for lost_after_ms is
// taken as gone: the frame in progress is released, the driver goes back to discovery, and the
// reconnection is counted as a restart.
#pragma once

#include <deque>
#include <memory>
#include <optional>
#include <string>

#include "firmware/lidar/lidar_source.hpp"
#include "firmware/lidar/livox/livox_decoder.hpp"
#include "firmware/lidar/livox/protocol.hpp"
#include "firmware/lidar/udp_receiver.hpp"

namespace tg::lidar::livox {

struct LivoxSourceConfig {
  std::string broadcast_code;             // the device to connect; "" takes the first that broadcasts
  std::string device_ip;                  // "" waits for its broadcast
  std::string host_ip = "127.0.0.1";      // the address the device sends data to (this computer's on the LiDAR LAN)
  std::string bind_address = "0.0.0.0";
  uint16_t broadcast_port = kBroadcastPort;
  uint16_t device_cmd_port = kDeviceCommandPort;
  uint16_t cmd_port = 56000, data_port = 56001, imu_port = 56002;
  ReturnMode return_mode = ReturnMode::kFirst;
  int imu_rate_hz = 200;                  // 0 or 200
  int heartbeat_ms = 1000;
  int ack_timeout_ms = 300;
  int lost_after_ms = 2000;
  int receive_buffer_bytes = 8 << 20;
  std::optional<Extrinsic> expected_extrinsic;  // compared with the device's read-back
  LivoxDecoderConfig decoder;
};

enum class LinkState : uint8_t { kDiscovering, kHandshaking, kConfiguring, kStreaming };

class LivoxSource final : public LidarSource {
 public:
  explicit LivoxSource(LivoxSourceConfig config);
  ~LivoxSource() override;
  std::optional<LidarFrame> next_frame(int timeout_ms) override;
  SourceCounters counters() const override;
  std::string driver() const override { return "livox"; }
  std::string device() const override;

  LinkState state() const { return state_; }
  const std::optional<Extrinsic>& device_extrinsic() const { return extrinsic_; }
  const LivoxExtraCounters& extra() const { return decoder_.extra(); }
  const std::string& firmware() const { return firmware_; }

 private:
  struct Pending {
    uint8_t cmd_set, cmd_id;
    std::vector<uint8_t> payload;
  };
  void on_control(std::span<const uint8_t> bytes, uint32_t src_ip);
  void send(uint8_t cmd_set, uint8_t cmd_id, std::vector<uint8_t> payload);
  void start_configuration();
  void next_step(int64_t now);
  void lose(const std::string& why);
  void tick(int64_t now);

  LivoxSourceConfig config_;
  LivoxDecoder decoder_;
  UdpReceiver receiver_;
  uint32_t device_ip_ = 0;
  std::string device_code_;
  LinkState state_ = LinkState::kDiscovering;
  uint16_t seq_ = 0;
  std::deque<Pending> steps_;
  std::optional<Pending> in_flight_;
  int retries_ = 0;
  int64_t sent_ns_ = 0, last_heartbeat_ns_ = 0, last_heard_ns_ = 0, last_attempt_ns_ = 0;
  bool was_streaming_ = false;
  int64_t restarts_ = 0, control_errors_ = 0;
  std::optional<Extrinsic> extrinsic_;
  std::string firmware_;
  std::string problem_;
  std::vector<LidarFrame> ready_;
  std::deque<LidarFrame> queue_;
};

}  // namespace tg::lidar::livox
