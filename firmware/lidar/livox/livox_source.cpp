#include "firmware/lidar/livox/livox_source.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <spdlog/spdlog.h>

#include <cmath>
#include <stdexcept>

#include "common/clock.hpp"

namespace tg::lidar::livox {
namespace {

uint32_t parse_ipv4(const std::string& text, const char* what) {
  in_addr a{};
  if (inet_pton(AF_INET, text.c_str(), &a) != 1) throw std::runtime_error(std::string(what) + " '" + text + "' is not an IPv4 address");
  return ntohl(a.s_addr);
}

std::string ip_text(uint32_t ip) {
  return std::to_string(ip >> 24) + "." + std::to_string((ip >> 16) & 255) + "." + std::to_string((ip >> 8) & 255) + "." +
         std::to_string(ip & 255);
}

}  // namespace

LivoxSource::LivoxSource(LivoxSourceConfig config)
    : config_(std::move(config)),
      decoder_([&] {
        auto d = config_.decoder;
        d.data_port = config_.data_port;
        d.imu_port = config_.imu_port;
        return d;
      }()),
      receiver_(UdpReceiverConfig{config_.bind_address, config_.receive_buffer_bytes},
                {config_.broadcast_port, config_.cmd_port, config_.data_port, config_.imu_port}) {
  parse_ipv4(config_.host_ip, "livox host_ip");
  if (!config_.device_ip.empty()) device_ip_ = parse_ipv4(config_.device_ip, "livox device_ip");
  device_code_ = config_.broadcast_code;
}

LivoxSource::~LivoxSource() {
  if (state_ == LinkState::kStreaming || state_ == LinkState::kConfiguring) {
    // Leave the device idle, as the SDK does: stop sampling, then disconnect.
    send(kSetGeneral, kCmdSampling, {0});
    send(kSetGeneral, kCmdDisconnect, {});
  }
}

std::string LivoxSource::device() const {
  std::string d = device_code_.empty() ? std::string("livox") : device_code_;
  if (device_ip_ != 0) d += " @ " + ip_text(device_ip_);
  return d;
}

void LivoxSource::send(uint8_t cmd_set, uint8_t cmd_id, std::vector<uint8_t> payload) {
  if (device_ip_ == 0) return;
  const auto bytes = encode({CmdType::kCommand, seq_++, cmd_set, cmd_id, std::move(payload)});
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(config_.device_cmd_port);
  to.sin_addr.s_addr = htonl(device_ip_);
  ::sendto(receiver_.fd(config_.cmd_port), bytes.data(), bytes.size(), 0, reinterpret_cast<sockaddr*>(&to), sizeof to);
}

void LivoxSource::start_configuration() {
  steps_.clear();
  steps_.push_back({kSetGeneral, kCmdDeviceInfo, {}});
  steps_.push_back({kSetLidar, kCmdReadExtrinsic, {}});
  steps_.push_back({kSetLidar, kCmdSetReturnMode, {static_cast<uint8_t>(config_.return_mode)}});
  steps_.push_back({kSetLidar, kCmdSetImuRate, {static_cast<uint8_t>(config_.imu_rate_hz > 0 ? 1 : 0)}});
  steps_.push_back({kSetGeneral, kCmdSampling, {1}});
  state_ = LinkState::kConfiguring;
  in_flight_.reset();
}

void LivoxSource::next_step(int64_t now) {
  if (steps_.empty()) {
    state_ = LinkState::kStreaming;
    last_heard_ns_ = now;
    last_heartbeat_ns_ = 0;
    if (was_streaming_) ++restarts_;
    was_streaming_ = true;
    spdlog::info("livox {}: streaming (firmware {})", device(), firmware_);
    return;
  }
  in_flight_ = steps_.front();
  steps_.pop_front();
  retries_ = 0;
  send(in_flight_->cmd_set, in_flight_->cmd_id, in_flight_->payload);
  sent_ns_ = now;
}

void LivoxSource::lose(const std::string& why) {
  spdlog::warn("livox {}: {}; reconnecting", device(), why);
  problem_ = why;
  decoder_.flush(ready_);
  decoder_.reset_stream();
  in_flight_.reset();
  steps_.clear();
  state_ = LinkState::kDiscovering;
  if (config_.device_ip.empty()) device_ip_ = 0;
  last_attempt_ns_ = 0;
}

void LivoxSource::on_control(std::span<const uint8_t> bytes, uint32_t src_ip) {
  ControlFrame f;
  const FrameError err = decode(bytes, f);
  if (err != FrameError::kNone) {
    ++control_errors_;
    problem_ = std::string("control frame: ") + livox::describe(err);
    return;
  }
  const int64_t now = clock::monotonic_ns();
  if (f.type == CmdType::kMessage && f.cmd_set == kSetGeneral && f.cmd_id == kCmdBroadcast) {
    const auto bc = parse_broadcast(f.payload);
    if (!bc) {
      ++control_errors_;
      return;
    }
    if (state_ == LinkState::kDiscovering && (config_.broadcast_code.empty() || bc->broadcast_code == config_.broadcast_code) &&
        (config_.device_ip.empty() || src_ip == device_ip_)) {
      device_ip_ = src_ip;
      device_code_ = bc->broadcast_code;
      state_ = LinkState::kHandshaking;
      last_attempt_ns_ = 0;
    }
    return;
  }
  if (f.type == CmdType::kMessage && f.cmd_id == kCmdAbnormalStatus) {
    problem_ = "device reports abnormal status";
    return;
  }
  if (f.type != CmdType::kAck || src_ip != device_ip_) return;
  last_heard_ns_ = now;
  if (f.cmd_set == kSetGeneral && f.cmd_id == kCmdHandshake && state_ == LinkState::kHandshaking) {
    if (parse_ret_code(f.payload).value_or(1) == 0) {
      start_configuration();
      next_step(now);
    }
    return;
  }
  if (f.cmd_set == kSetGeneral && f.cmd_id == kCmdHeartbeat) return;  // last_heard_ns_ is what counts
  if (state_ != LinkState::kConfiguring || !in_flight_ || f.cmd_set != in_flight_->cmd_set || f.cmd_id != in_flight_->cmd_id) return;
  if (f.cmd_set == kSetGeneral && f.cmd_id == kCmdDeviceInfo) {
    if (const auto info = parse_device_info_ack(f.payload)) {
      firmware_ = std::to_string(info->firmware[0]) + "." + std::to_string(info->firmware[1]) + "." +
                  std::to_string(info->firmware[2]) + "." + std::to_string(info->firmware[3]);
    }
  } else if (f.cmd_set == kSetLidar && f.cmd_id == kCmdReadExtrinsic) {
    extrinsic_ = parse_extrinsic_ack(f.payload);
    if (extrinsic_ && config_.expected_extrinsic) {
      const auto& e = *config_.expected_extrinsic;
      const bool same = std::abs(e.roll_deg - extrinsic_->roll_deg) < 0.01f && std::abs(e.pitch_deg - extrinsic_->pitch_deg) < 0.01f &&
                        std::abs(e.yaw_deg - extrinsic_->yaw_deg) < 0.01f && e.x_mm == extrinsic_->x_mm &&
                        e.y_mm == extrinsic_->y_mm && e.z_mm == extrinsic_->z_mm;
      if (!same) problem_ = "device extrinsic differs from the configured one (points may already be transformed)";
    }
  } else if (parse_ret_code(f.payload).value_or(1) != 0) {
    // A setting the device refused (e.g. dual return on a Mid-40): go on, report it.
    problem_ = "device refused command " + std::to_string(f.cmd_set) + "/" + std::to_string(f.cmd_id);
  }
  next_step(now);
}

void LivoxSource::tick(int64_t now) {
  const int64_t ack_timeout = static_cast<int64_t>(config_.ack_timeout_ms) * clock::kNsPerMs;
  switch (state_) {
    case LinkState::kDiscovering:
      if (!config_.device_ip.empty()) {
        device_ip_ = parse_ipv4(config_.device_ip, "livox device_ip");
        state_ = LinkState::kHandshaking;
        last_attempt_ns_ = 0;
      }
      break;
    case LinkState::kHandshaking:
      if (now - last_attempt_ns_ > ack_timeout) {
        send(kSetGeneral, kCmdHandshake,
             encode_handshake({parse_ipv4(config_.host_ip, "host_ip"), receiver_.bound_port(2), receiver_.bound_port(1),
                               receiver_.bound_port(3)}));
        last_attempt_ns_ = now;
      }
      break;
    case LinkState::kConfiguring:
      if (in_flight_ && now - sent_ns_ > ack_timeout) {
        if (++retries_ > 3) {
          lose("no answer to command " + std::to_string(in_flight_->cmd_set) + "/" + std::to_string(in_flight_->cmd_id));
        } else {
          send(in_flight_->cmd_set, in_flight_->cmd_id, in_flight_->payload);
          sent_ns_ = now;
        }
      }
      break;
    case LinkState::kStreaming:
      if (now - last_heartbeat_ns_ >= static_cast<int64_t>(config_.heartbeat_ms) * clock::kNsPerMs) {
        send(kSetGeneral, kCmdHeartbeat, {});
        last_heartbeat_ns_ = now;
      }
      if (now - last_heard_ns_ > static_cast<int64_t>(config_.lost_after_ms) * clock::kNsPerMs) {
        lose("device silent for " + std::to_string((now - last_heard_ns_) / clock::kNsPerMs) + " ms");
      }
      break;
  }
}

std::optional<LidarFrame> LivoxSource::next_frame(int timeout_ms) {
  const int64_t end = clock::monotonic_ns() + static_cast<int64_t>(timeout_ms) * clock::kNsPerMs;
  while (queue_.empty()) {
    const int64_t now = clock::monotonic_ns();
    tick(now);
    if (now >= end) break;
    const int wait_ms = static_cast<int>(std::min<int64_t>((end - now) / clock::kNsPerMs + 1, 20));
    receiver_.poll(wait_ms, [&](uint16_t port, std::span<const uint8_t> payload, uint32_t src_ip, uint16_t, int64_t arrival_ns) {
      if (port == receiver_.bound_port(0) || port == receiver_.bound_port(1)) {
        on_control(payload, src_ip);
      } else if (state_ == LinkState::kStreaming && src_ip == device_ip_) {
        last_heard_ns_ = clock::monotonic_ns();
        decoder_.add(port == receiver_.bound_port(2) ? config_.data_port : config_.imu_port, payload, arrival_ns, ready_);
      }
    });
    for (auto& f : ready_) queue_.push_back(std::move(f));
    ready_.clear();
  }
  if (queue_.empty()) return std::nullopt;
  LidarFrame f = std::move(queue_.front());
  queue_.pop_front();
  return f;
}

SourceCounters LivoxSource::counters() const {
  SourceCounters c = decoder_.counters();
  c.restarts = restarts_;
  c.malformed += control_errors_;
  if (!problem_.empty() && c.last_problem.empty()) c.last_problem = problem_;
  return c;
}

}  // namespace tg::lidar::livox
