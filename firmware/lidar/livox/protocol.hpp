// Livox SDK v1 control protocol (Mid-40/70, Horizon, Tele, Avia), from Livox-SDK's livox_def.h and its
// communication-protocol document: every control message is one UDP datagram
//   sof 0xAA | version 1 | length u16 | cmd_type u8 | seq u16 | crc16 (of the 7 bytes before) |
//   cmd_set u8 | cmd_id u8 | payload | crc32 (of everything before)
// little-endian; CRC-16/MCRF4XX seeded 0x4c49, CRC-32 (802.3) seeded 0x564f580a. Pure: build and
// parse bytes; the driver (livox_source) and the emulator (firmware/tools/livox_emulator) own sockets.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace tg::lidar::livox {

inline constexpr uint16_t kBroadcastPort = 55000;   // devices broadcast their presence to this port
inline constexpr uint16_t kDeviceCommandPort = 65000;
inline constexpr size_t kBroadcastCodeBytes = 16;

enum class CmdType : uint8_t { kCommand = 0, kAck = 1, kMessage = 2 };

// cmd_set 0: general
inline constexpr uint8_t kSetGeneral = 0;
inline constexpr uint8_t kCmdBroadcast = 0x00;
inline constexpr uint8_t kCmdHandshake = 0x01;
inline constexpr uint8_t kCmdDeviceInfo = 0x02;
inline constexpr uint8_t kCmdHeartbeat = 0x03;
inline constexpr uint8_t kCmdSampling = 0x04;
inline constexpr uint8_t kCmdDisconnect = 0x06;
inline constexpr uint8_t kCmdAbnormalStatus = 0x07;
// cmd_set 1: LiDAR
inline constexpr uint8_t kSetLidar = 1;
inline constexpr uint8_t kCmdReadExtrinsic = 0x02;
inline constexpr uint8_t kCmdSetReturnMode = 0x06;
inline constexpr uint8_t kCmdSetImuRate = 0x08;
inline constexpr uint8_t kCmdUtcSync = 0x0A;

enum class DeviceType : uint8_t { kHub = 0, kMid40 = 1, kTele = 2, kHorizon = 3, kMid70 = 6, kAvia = 7 };
enum class ReturnMode : uint8_t { kFirst = 0, kStrongest = 1, kDual = 2 };

struct ControlFrame {
  CmdType type = CmdType::kCommand;
  uint16_t seq = 0;
  uint8_t cmd_set = 0;
  uint8_t cmd_id = 0;
  std::vector<uint8_t> payload;
};

enum class FrameError : uint8_t { kNone, kShort, kBadSof, kBadVersion, kBadLength, kBadHeaderCrc, kBadCrc };
const char* describe(FrameError e);

uint16_t crc16(std::span<const uint8_t> bytes);
uint32_t crc32(std::span<const uint8_t> bytes);

std::vector<uint8_t> encode(const ControlFrame& frame);
FrameError decode(std::span<const uint8_t> bytes, ControlFrame& out);

// Payloads.
struct Broadcast {
  std::string broadcast_code;  // serial-like code printed on the device, <= 15 characters
  DeviceType type = DeviceType::kHorizon;
};
std::vector<uint8_t> encode_broadcast(const Broadcast& b);
std::optional<Broadcast> parse_broadcast(std::span<const uint8_t> payload);

struct Handshake {
  uint32_t host_ipv4 = 0;  // host byte order
  uint16_t data_port = 0, cmd_port = 0, imu_port = 0;
};
std::vector<uint8_t> encode_handshake(const Handshake& h);
std::optional<Handshake> parse_handshake(std::span<const uint8_t> payload);

struct HeartbeatAck {
  uint8_t ret_code = 0;
  uint8_t work_state = 0;   // 0 init, 1 normal, 2 power-saving, 3 standby, 4 error
  uint8_t feature = 0;
  uint32_t ack_msg = 0;     // status code / progress
};
std::vector<uint8_t> encode_heartbeat_ack(const HeartbeatAck& h);
std::optional<HeartbeatAck> parse_heartbeat_ack(std::span<const uint8_t> payload);

struct Extrinsic {
  float roll_deg = 0, pitch_deg = 0, yaw_deg = 0;
  int32_t x_mm = 0, y_mm = 0, z_mm = 0;
};
std::vector<uint8_t> encode_extrinsic_ack(const Extrinsic& e);  // ret_code 0 + parameters
std::optional<Extrinsic> parse_extrinsic_ack(std::span<const uint8_t> payload);

struct DeviceInfo {
  std::array<uint8_t, 4> firmware{};
};
std::optional<DeviceInfo> parse_device_info_ack(std::span<const uint8_t> payload);

// Acks that carry only ret_code (0 success).
std::optional<uint8_t> parse_ret_code(std::span<const uint8_t> payload);

}  // namespace tg::lidar::livox
