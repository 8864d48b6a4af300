#include "firmware/lidar/livox/protocol.hpp"

#include <algorithm>

#include "firmware/lidar/le_bytes.hpp"

namespace tg::lidar::livox {
namespace {

using namespace tg::wire;

constexpr uint8_t kSof = 0xAA;
constexpr uint8_t kVersion = 1;
constexpr size_t kPreambleBytes = 9;  // sof, version, length, type, seq, crc16
constexpr size_t kWrapperBytes = kPreambleBytes + 2 + 4;
constexpr uint16_t kSeed16 = 0x4c49;
constexpr uint32_t kSeed32 = 0x564f580a;

}  // namespace

const char* describe(FrameError e) {
  switch (e) {
    case FrameError::kNone: return "ok";
    case FrameError::kShort: return "shorter than a control frame";
    case FrameError::kBadSof: return "no start-of-frame 0xAA";
    case FrameError::kBadVersion: return "unknown protocol version";
    case FrameError::kBadLength: return "length field disagrees with the datagram";
    case FrameError::kBadHeaderCrc: return "header CRC-16 mismatch";
    case FrameError::kBadCrc: return "CRC-32 mismatch";
  }
  return "?";
}

uint16_t crc16(std::span<const uint8_t> bytes) {
  // CRC-16/MCRF4XX: polynomial 0x1021 reflected (0x8408), no final XOR; Livox seeds it.
  uint16_t crc = kSeed16;
  for (uint8_t b : bytes) {
    crc ^= b;
    for (int i = 0; i < 8; ++i) crc = static_cast<uint16_t>((crc & 1) ? (crc >> 1) ^ 0x8408 : crc >> 1);
  }
  return crc;
}

uint32_t crc32(std::span<const uint8_t> bytes) {
  // CRC-32 (IEEE 802.3, reflected 0xEDB88320) with Livox's seed in place of 0.
  uint32_t crc = kSeed32 ^ 0xffffffffU;
  for (uint8_t b : bytes) {
    crc ^= b;
    for (int i = 0; i < 8; ++i) crc = (crc & 1) ? (crc >> 1) ^ 0xEDB88320U : crc >> 1;
  }
  return crc ^ 0xffffffffU;
}

std::vector<uint8_t> encode(const ControlFrame& f) {
  const size_t length = kWrapperBytes + f.payload.size();
  std::vector<uint8_t> out(length);
  out[0] = kSof;
  out[1] = kVersion;
  put_u16le(&out[2], static_cast<uint16_t>(length));
  out[4] = static_cast<uint8_t>(f.type);
  put_u16le(&out[5], f.seq);
  put_u16le(&out[7], crc16(std::span<const uint8_t>(out.data(), 7)));
  out[9] = f.cmd_set;
  out[10] = f.cmd_id;
  std::copy(f.payload.begin(), f.payload.end(), out.begin() + 11);
  put_u32le(&out[length - 4], crc32(std::span<const uint8_t>(out.data(), length - 4)));
  return out;
}

FrameError decode(std::span<const uint8_t> b, ControlFrame& out) {
  if (b.size() < kWrapperBytes) return FrameError::kShort;
  if (b[0] != kSof) return FrameError::kBadSof;
  if (b[1] != kVersion) return FrameError::kBadVersion;
  const size_t length = u16le(b, 2);
  if (length != b.size()) return FrameError::kBadLength;
  if (crc16(b.first(7)) != u16le(b, 7)) return FrameError::kBadHeaderCrc;
  if (crc32(b.first(length - 4)) != u32le(b, length - 4)) return FrameError::kBadCrc;
  out.type = static_cast<CmdType>(b[4]);
  out.seq = u16le(b, 5);
  out.cmd_set = b[9];
  out.cmd_id = b[10];
  out.payload.assign(b.begin() + 11, b.begin() + static_cast<std::ptrdiff_t>(length - 4));
  return FrameError::kNone;
}

std::vector<uint8_t> encode_broadcast(const Broadcast& bc) {
  std::vector<uint8_t> p(kBroadcastCodeBytes + 3, 0);
  std::copy_n(bc.broadcast_code.begin(), std::min(bc.broadcast_code.size(), kBroadcastCodeBytes - 1), p.begin());
  p[kBroadcastCodeBytes] = static_cast<uint8_t>(bc.type);
  return p;
}

std::optional<Broadcast> parse_broadcast(std::span<const uint8_t> p) {
  if (p.size() < kBroadcastCodeBytes + 1) return std::nullopt;
  Broadcast bc;
  const auto code = p.first(kBroadcastCodeBytes);
  const auto end = std::find(code.begin(), code.end(), 0);
  bc.broadcast_code.assign(code.begin(), end);
  if (!std::all_of(bc.broadcast_code.begin(), bc.broadcast_code.end(), [](char c) { return c > 32 && c < 127; })) return std::nullopt;
  bc.type = static_cast<DeviceType>(p[kBroadcastCodeBytes]);
  return bc;
}

std::vector<uint8_t> encode_handshake(const Handshake& h) {
  std::vector<uint8_t> p(10);
  // The address travels as its four octets in network order (a.b.c.d -> a first).
  p[0] = static_cast<uint8_t>(h.host_ipv4 >> 24);
  p[1] = static_cast<uint8_t>(h.host_ipv4 >> 16);
  p[2] = static_cast<uint8_t>(h.host_ipv4 >> 8);
  p[3] = static_cast<uint8_t>(h.host_ipv4);
  put_u16le(&p[4], h.data_port);
  put_u16le(&p[6], h.cmd_port);
  put_u16le(&p[8], h.imu_port);
  return p;
}

std::optional<Handshake> parse_handshake(std::span<const uint8_t> p) {
  if (p.size() < 8) return std::nullopt;
  Handshake h;
  h.host_ipv4 = u32be(p, 0);
  h.data_port = u16le(p, 4);
  h.cmd_port = u16le(p, 6);
  h.imu_port = p.size() >= 10 ? u16le(p, 8) : 0;  // older devices (Mid-40) have no IMU port
  return h;
}

std::vector<uint8_t> encode_heartbeat_ack(const HeartbeatAck& h) {
  std::vector<uint8_t> p(7);
  p[0] = h.ret_code;
  p[1] = h.work_state;
  p[2] = h.feature;
  put_u32le(&p[3], h.ack_msg);
  return p;
}

std::optional<HeartbeatAck> parse_heartbeat_ack(std::span<const uint8_t> p) {
  if (p.size() < 7) return std::nullopt;
  return HeartbeatAck{p[0], p[1], p[2], u32le(p, 3)};
}

std::vector<uint8_t> encode_extrinsic_ack(const Extrinsic& e) {
  std::vector<uint8_t> p(25);
  p[0] = 0;
  put_f32le(&p[1], e.roll_deg);
  put_f32le(&p[5], e.pitch_deg);
  put_f32le(&p[9], e.yaw_deg);
  put_i32le(&p[13], e.x_mm);
  put_i32le(&p[17], e.y_mm);
  put_i32le(&p[21], e.z_mm);
  return p;
}

std::optional<Extrinsic> parse_extrinsic_ack(std::span<const uint8_t> p) {
  if (p.size() < 25 || p[0] != 0) return std::nullopt;
  return Extrinsic{f32le(p, 1), f32le(p, 5), f32le(p, 9), i32le(p, 13), i32le(p, 17), i32le(p, 21)};
}

std::optional<DeviceInfo> parse_device_info_ack(std::span<const uint8_t> p) {
  if (p.size() < 5 || p[0] != 0) return std::nullopt;
  DeviceInfo d;
  std::copy_n(p.begin() + 1, 4, d.firmware.begin());
  return d;
}

std::optional<uint8_t> parse_ret_code(std::span<const uint8_t> p) {
  if (p.empty()) return std::nullopt;
  return p[0];
}

}  // namespace tg::lidar::livox
