// The Modbus-TCP register map between tg-host (client) and the arm controller (server): the one
// header the code uses. proto/modbus_register_map.md is generated from kRegisters by
// `tg-modbus-map --markdown`, and a unit test keeps the two equal.
//
// All registers are holding registers (function codes 0x03 read, 0x06 / 0x10 write), wire addresses
// 0-based (mbpoll and many PLC tools show address + 1). 32-bit values take two registers, high word
// first ("ABCD", big-endian word order). Lengths are millimetres, retraction is measured from the
// working position (0 = GPR at its working distance from the lining, larger = further away).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace tg::modbus_map {

inline constexpr uint16_t kMapVersion = 1;
inline constexpr int kActuators = 4;          // 0 arm, 1-3 antennas (as tg::arm_state)
inline constexpr int kDirections = 2;         // 0: end A leading (forward), 1: end B leading (reverse)
inline constexpr uint16_t kMaxRetractionMm = 1000;

enum class Type : uint8_t { kU16, kS16, kU32, kS32 };
enum class Access : uint8_t { kHostWrites, kArmWrites, kReadOnly };

struct Register {
  uint16_t address;
  Type type;
  Access access;
  std::string_view name;
  std::string_view unit;
  int64_t min;
  int64_t max;
  std::string_view meaning;
};

constexpr int words(Type t) { return (t == Type::kU32 || t == Type::kS32) ? 2 : 1; }

// System state written by the host.
enum class SystemState : uint16_t { kInit = 0, kRun = 1, kDegraded = 2, kFailsafe = 3 };
// Why the fail-safe is active: bit mask in kFailsafeReasons.
enum FailsafeReason : uint16_t {
  kReasonHeadSilent = 1u << 0,      // a configured head has sent no LiDAR frame for > its timeout
  kReasonInputStale = 1u << 1,      // odometry or arm state too old
  kReasonPipelineStale = 1u << 2,   // the pipeline has not produced a decision in time
  kReasonBadInput = 1u << 3,        // input the pipeline could not trust (NaNs, out-of-range arm state)
  kReasonStartup = 1u << 4,         // not every head has been heard from since start
};

// Block addresses.
inline constexpr uint16_t kHostBlock = 0;     // written by the host, read back by anyone
inline constexpr uint16_t kHostBlockWords = 48;
inline constexpr uint16_t kObstacleBlock[kDirections] = {16, 32};
inline constexpr uint16_t kObstacleBlockWords = 16;
inline constexpr uint16_t kArmBlock = 100;    // written by the arm controller, read by the host
inline constexpr uint16_t kArmBlockWords = 12;
inline constexpr uint16_t kInfoBlock = 200;   // constant, read-only
inline constexpr uint16_t kInfoBlockWords = 2;

// Host block.
inline constexpr uint16_t kHostHeartbeat = 0;
inline constexpr uint16_t kCommandSequence = 1;
inline constexpr uint16_t kSystemState = 2;
inline constexpr uint16_t kFailsafe = 3;
inline constexpr uint16_t kFailsafeReasons = 4;
inline constexpr uint16_t kLeadingDirection = 5;
inline constexpr uint16_t kOverallRisk = 6;
inline constexpr uint16_t kCommandedRetraction = 8;  // + actuator
// Obstacle block, offsets from kObstacleBlock[direction].
inline constexpr uint16_t kObValid = 0;
inline constexpr uint16_t kObClass = 1;
inline constexpr uint16_t kObRisk = 2;
inline constexpr uint16_t kObActuator = 3;
inline constexpr uint16_t kObDistanceAhead = 4;  // u32
inline constexpr uint16_t kObClearance = 6;
inline constexpr uint16_t kObLateral = 7;
inline constexpr uint16_t kObVertical = 8;
inline constexpr uint16_t kObSize = 9;           // + axis (along track, lateral, vertical)
inline constexpr uint16_t kObTrackId = 12;       // u32
inline constexpr uint16_t kObChainage = 14;      // s32
// Arm block.
inline constexpr uint16_t kArmHeartbeat = 100;
inline constexpr uint16_t kAckSequence = 101;
inline constexpr uint16_t kControllerState = 102;
inline constexpr uint16_t kFaultCode = 103;
inline constexpr uint16_t kArmRetraction = 104;  // + actuator, measured
inline constexpr uint16_t kArmTarget = 108;      // + actuator, being moved to
// Info block.
inline constexpr uint16_t kInfoMapVersion = 200;
inline constexpr uint16_t kInfoActuators = 201;

// Every register, in address order: the source of the documented table and of the server's checks.
const std::span<const Register> registers();
// The register that starts at `address`, or nullptr for an address no register starts at.
const Register* find(uint16_t address);
// The register covering `address` (also the low word of a 32-bit value).
const Register* covering(uint16_t address);

// What the host writes each cycle.
struct ObstacleReport {
  bool valid = false;
  uint16_t obstacle_class = 0;     // tg::obstacle::CLASS_*
  uint16_t risk = 0;               // tg::obstacle::RISK_*
  int16_t actuator = -1;           // -1 none, else arm_state index
  uint32_t distance_ahead_mm = 0;
  int16_t clearance_mm = 0;        // signed, negative = intrusion (saturated to int16)
  int16_t lateral_mm = 0;          // vehicle y of the centroid
  int16_t vertical_mm = 0;         // vehicle z of the centroid
  std::array<uint16_t, 3> size_mm{};
  uint32_t track_id = 0;
  int32_t chainage_mm = 0;
  bool operator==(const ObstacleReport&) const = default;
};

struct HostCommand {
  uint16_t heartbeat = 0;
  uint16_t sequence = 0;
  SystemState state = SystemState::kInit;
  bool failsafe = true;
  uint16_t failsafe_reasons = kReasonStartup;
  int16_t leading_direction = 0;   // tg::odometry::DIRECTION_*
  uint16_t overall_risk = 0;
  std::array<uint16_t, kActuators> retraction_mm{};
  std::array<ObstacleReport, kDirections> urgent{};
  bool operator==(const HostCommand&) const = default;
};

// What the arm controller reports.
struct ArmReport {
  uint16_t heartbeat = 0;
  uint16_t acknowledged_sequence = 0;
  uint16_t controller_state = 4;  // tg::arm_state::CONTROLLER_*
  uint16_t fault_code = 0;
  std::array<int16_t, kActuators> retraction_mm{};
  std::array<int16_t, kActuators> target_mm{};
  bool operator==(const ArmReport&) const = default;
};

using HostWords = std::array<uint16_t, kHostBlockWords>;
using ArmWords = std::array<uint16_t, kArmBlockWords>;

HostWords encode(const HostCommand& command);
ArmWords encode(const ArmReport& report);
// Decoding checks every value against its documented range; the error names the register and value.
struct DecodeError {
  uint16_t address;
  std::string message;
};
std::optional<DecodeError> decode(std::span<const uint16_t, kHostBlockWords> words, HostCommand& out);
std::optional<DecodeError> decode(std::span<const uint16_t, kArmBlockWords> words, ArmReport& out);
// A value written to `address` (raw register contents, 32-bit values as two words) within its range?
std::optional<DecodeError> check_value(uint16_t address, std::span<const uint16_t> words);

// The fail-safe command: everything fully retracted, flag and reasons set.
HostCommand failsafe_command(uint16_t reasons);

// The documented table, as proto/modbus_register_map.md holds it.
std::string markdown_table();

// 32-bit helpers, high word first.
constexpr void put_u32(uint16_t* words, uint32_t value) {
  words[0] = static_cast<uint16_t>(value >> 16);
  words[1] = static_cast<uint16_t>(value & 0xFFFFu);
}
constexpr uint32_t get_u32(const uint16_t* words) {
  return (static_cast<uint32_t>(words[0]) << 16) | words[1];
}

}  // namespace tg::modbus_map
