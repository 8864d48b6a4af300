#include "proto/modbus_map.hpp"

#include <algorithm>
#include <cstdio>
#include <limits>
#include <vector>

namespace tg::modbus_map {
namespace {

// Names of the per-direction obstacle registers need storage that outlives the table.
struct NamedRegister {
  std::string name;
  std::string meaning;
  Register reg;
};

std::vector<NamedRegister> build_table() {
  std::vector<NamedRegister> t;
  auto add = [&](uint16_t address, Type type, Access access, std::string name, std::string_view unit,
                 int64_t min, int64_t max, std::string meaning) {
    t.push_back({std::move(name), std::move(meaning), Register{address, type, access, {}, unit, min, max, {}}});
  };
  const auto host = Access::kHostWrites;
  const auto arm = Access::kArmWrites;
  add(kHostHeartbeat, Type::kU16, host, "host_heartbeat", "count", 0, 65535,
      "+1 on every host write cycle (about 20 Hz), wraps; the controller retracts everything when it stops changing");
  add(kCommandSequence, Type::kU16, host, "command_sequence", "count", 0, 65535,
      "+1 whenever the host computes a new command; the controller echoes it in acknowledged_sequence");
  add(kSystemState, Type::kU16, host, "system_state", "enum", 0, 3, "0 init, 1 run, 2 degraded, 3 fail-safe");
  add(kFailsafe, Type::kU16, host, "failsafe", "flag", 0, 1,
      "1: retract every actuator fully (commanded_retraction holds the fail-safe positions)");
  add(kFailsafeReasons, Type::kU16, host, "failsafe_reasons", "bits", 0, 31,
      "bit 0 head silent, 1 input stale, 2 pipeline stale, 3 bad input, 4 start-up");
  add(kLeadingDirection, Type::kS16, host, "leading_direction", "enum", -1, 1,
      "1 end A leads (forward), -1 end B leads (reverse), 0 standstill");
  add(kOverallRisk, Type::kU16, host, "overall_risk", "enum", 0, 3, "0 none, 1 notice, 2 warning, 3 alarm");
  // Reserved words keep the host block contiguous, so that one write (0x10) carries all of it.
  for (uint16_t r : {uint16_t{7}, uint16_t{12}, uint16_t{13}, uint16_t{14}, uint16_t{15}}) {
    add(r, Type::kU16, host, "reserved_" + std::to_string(r), "-", 0, 0, "reserved, write 0");
  }
  const char* actuator_names[kActuators] = {"arm", "antenna_1", "antenna_2", "antenna_3"};
  for (int a = 0; a < kActuators; ++a) {
    add(static_cast<uint16_t>(kCommandedRetraction + a), Type::kU16, host,
        std::string("commanded_retraction_") + actuator_names[a], "mm", 0, kMaxRetractionMm,
        std::string("target retraction of the ") + actuator_names[a] + " from its working position");
  }
  const char* dir_names[kDirections] = {"a", "b"};
  const char* dir_text[kDirections] = {"ahead of end A (forward)", "ahead of end B (reverse)"};
  for (int d = 0; d < kDirections; ++d) {
    const auto base = kObstacleBlock[d];
    const std::string p = std::string("urgent_") + dir_names[d] + "_";
    const std::string w = std::string(" of the most urgent obstacle ") + dir_text[d];
    auto at = [&](uint16_t offset) { return static_cast<uint16_t>(base + offset); };
    add(at(kObValid), Type::kU16, host, p + "valid", "flag", 0, 1, "1: the fields below describe an obstacle" + w);
    add(at(kObClass), Type::kU16, host, p + "class", "enum", 0, 5,
        "class" + w + ": 0 unknown, 1 raised object, 2 cable, 3 anchor section, 4 catenary frame, 5 cross-section change");
    add(at(kObRisk), Type::kU16, host, p + "risk", "enum", 0, 3, "risk level" + w);
    add(at(kObActuator), Type::kS16, host, p + "actuator", "index", -1, kActuators - 1,
        "actuator whose envelope it threatens, -1 none");
    add(at(kObDistanceAhead), Type::kU32, host, p + "distance_ahead", "mm", 0, 100000,
        "along-track distance from the arm's leading face" + w);
    add(at(kObClearance), Type::kS16, host, p + "clearance", "mm", -32768, 32767,
        "signed clearance to the plain envelope" + w + ", negative = intrusion (saturated)");
    add(at(kObLateral), Type::kS16, host, p + "lateral", "mm", -32768, 32767, "vehicle y (left) of the centroid" + w);
    add(at(kObVertical), Type::kS16, host, p + "vertical", "mm", -32768, 32767,
        "vehicle z (above rail top) of the centroid" + w);
    const char* axis[3] = {"along track", "lateral", "vertical"};
    for (int i = 0; i < 3; ++i) {
      add(at(static_cast<uint16_t>(kObSize + i)), Type::kU16, host, p + "size_" + "xyz"[i], "mm", 0, 65535,
          std::string("bounding-box extent ") + axis[i] + w);
    }
    add(at(kObTrackId), Type::kU32, host, p + "track_id", "id", 0, 0xFFFFFFFF, "stable track id" + w);
    add(at(kObChainage), Type::kS32, host, p + "chainage", "mm", std::numeric_limits<int32_t>::min(),
        std::numeric_limits<int32_t>::max(), "track position (chainage)" + w);
  }
  add(kArmHeartbeat, Type::kU16, arm, "arm_heartbeat", "count", 0, 65535, "+1 per controller cycle, wraps");
  add(kAckSequence, Type::kU16, arm, "acknowledged_sequence", "count", 0, 65535,
      "last command_sequence the controller applied");
  add(kControllerState, Type::kU16, arm, "controller_state", "enum", 0, 4,
      "0 at target, 1 moving, 2 fault, 3 safe (retracted on its own), 4 unknown");
  add(kFaultCode, Type::kU16, arm, "fault_code", "code", 0, 65535, "controller-specific fault code, 0 none");
  for (int a = 0; a < kActuators; ++a) {
    add(static_cast<uint16_t>(kArmRetraction + a), Type::kS16, arm, std::string("retraction_") + actuator_names[a],
        "mm", -100, kMaxRetractionMm, std::string("measured retraction of the ") + actuator_names[a]);
  }
  for (int a = 0; a < kActuators; ++a) {
    add(static_cast<uint16_t>(kArmTarget + a), Type::kS16, arm, std::string("target_") + actuator_names[a], "mm",
        -100, kMaxRetractionMm, std::string("retraction the ") + actuator_names[a] + " is moving to");
  }
  add(kInfoMapVersion, Type::kU16, Access::kReadOnly, "map_version", "version", kMapVersion, kMapVersion,
      "version of this register map");
  add(kInfoActuators, Type::kU16, Access::kReadOnly, "actuator_count", "count", kActuators, kActuators,
      "actuators the controller drives");
  std::sort(t.begin(), t.end(), [](const auto& a, const auto& b) { return a.reg.address < b.reg.address; });
  return t;
}

struct Table {
  std::vector<NamedRegister> named = build_table();
  std::vector<Register> regs;
  Table() {
    regs.reserve(named.size());
    for (auto& n : named) {
      Register r = n.reg;
      r.name = n.name;
      r.meaning = n.meaning;
      regs.push_back(r);
    }
  }
};

const Table& table() {
  static const Table t;
  return t;
}

int64_t read_value(const Register& r, const uint16_t* w) {
  switch (r.type) {
    case Type::kU16: return w[0];
    case Type::kS16: return static_cast<int16_t>(w[0]);
    case Type::kU32: return get_u32(w);
    case Type::kS32: return static_cast<int32_t>(get_u32(w));
  }
  return 0;
}

// Checks every register in [first, first + n) of a block; returns the first violation.
std::optional<DecodeError> check_block(uint16_t first, std::span<const uint16_t> w) {
  for (const auto& r : table().regs) {
    if (r.address < first || r.address + words(r.type) > first + static_cast<int64_t>(w.size())) continue;
    const int64_t v = read_value(r, &w[r.address - first]);
    if (v < r.min || v > r.max) {
      return DecodeError{r.address, std::string(r.name) + " (register " + std::to_string(r.address) + ") = " +
                                        std::to_string(v) + ", expected " + std::to_string(r.min) + ".." +
                                        std::to_string(r.max)};
    }
  }
  return std::nullopt;
}

}  // namespace

const std::span<const Register> registers() { return table().regs; }

const Register* find(uint16_t address) {
  for (const auto& r : table().regs)
    if (r.address == address) return &r;
  return nullptr;
}

const Register* covering(uint16_t address) {
  for (const auto& r : table().regs)
    if (address >= r.address && address < r.address + words(r.type)) return &r;
  return nullptr;
}

std::optional<DecodeError> check_value(uint16_t address, std::span<const uint16_t> w) {
  return check_block(address, w);
}

HostWords encode(const HostCommand& c) {
  HostWords w{};
  w[kHostHeartbeat] = c.heartbeat;
  w[kCommandSequence] = c.sequence;
  w[kSystemState] = static_cast<uint16_t>(c.state);
  w[kFailsafe] = c.failsafe ? 1 : 0;
  w[kFailsafeReasons] = c.failsafe_reasons;
  w[kLeadingDirection] = static_cast<uint16_t>(c.leading_direction);
  w[kOverallRisk] = c.overall_risk;
  for (int a = 0; a < kActuators; ++a) w[kCommandedRetraction + a] = c.retraction_mm[a];
  for (int d = 0; d < kDirections; ++d) {
    uint16_t* b = &w[kObstacleBlock[d]];
    const auto& o = c.urgent[d];
    b[kObValid] = o.valid ? 1 : 0;
    b[kObClass] = o.obstacle_class;
    b[kObRisk] = o.risk;
    b[kObActuator] = static_cast<uint16_t>(o.actuator);
    put_u32(&b[kObDistanceAhead], o.distance_ahead_mm);
    b[kObClearance] = static_cast<uint16_t>(o.clearance_mm);
    b[kObLateral] = static_cast<uint16_t>(o.lateral_mm);
    b[kObVertical] = static_cast<uint16_t>(o.vertical_mm);
    for (int i = 0; i < 3; ++i) b[kObSize + i] = o.size_mm[i];
    put_u32(&b[kObTrackId], o.track_id);
    put_u32(&b[kObChainage], static_cast<uint32_t>(o.chainage_mm));
  }
  return w;
}

ArmWords encode(const ArmReport& r) {
  ArmWords w{};
  w[kArmHeartbeat - kArmBlock] = r.heartbeat;
  w[kAckSequence - kArmBlock] = r.acknowledged_sequence;
  w[kControllerState - kArmBlock] = r.controller_state;
  w[kFaultCode - kArmBlock] = r.fault_code;
  for (int a = 0; a < kActuators; ++a) {
    w[kArmRetraction - kArmBlock + a] = static_cast<uint16_t>(r.retraction_mm[a]);
    w[kArmTarget - kArmBlock + a] = static_cast<uint16_t>(r.target_mm[a]);
  }
  return w;
}

std::optional<DecodeError> decode(std::span<const uint16_t, kHostBlockWords> w, HostCommand& c) {
  if (auto e = check_block(kHostBlock, w)) return e;
  c.heartbeat = w[kHostHeartbeat];
  c.sequence = w[kCommandSequence];
  c.state = static_cast<SystemState>(w[kSystemState]);
  c.failsafe = w[kFailsafe] != 0;
  c.failsafe_reasons = w[kFailsafeReasons];
  c.leading_direction = static_cast<int16_t>(w[kLeadingDirection]);
  c.overall_risk = w[kOverallRisk];
  for (int a = 0; a < kActuators; ++a) c.retraction_mm[a] = w[kCommandedRetraction + a];
  for (int d = 0; d < kDirections; ++d) {
    const uint16_t* b = &w[kObstacleBlock[d]];
    auto& o = c.urgent[d];
    o.valid = b[kObValid] != 0;
    o.obstacle_class = b[kObClass];
    o.risk = b[kObRisk];
    o.actuator = static_cast<int16_t>(b[kObActuator]);
    o.distance_ahead_mm = get_u32(&b[kObDistanceAhead]);
    o.clearance_mm = static_cast<int16_t>(b[kObClearance]);
    o.lateral_mm = static_cast<int16_t>(b[kObLateral]);
    o.vertical_mm = static_cast<int16_t>(b[kObVertical]);
    for (int i = 0; i < 3; ++i) o.size_mm[i] = b[kObSize + i];
    o.track_id = get_u32(&b[kObTrackId]);
    o.chainage_mm = static_cast<int32_t>(get_u32(&b[kObChainage]));
  }
  return std::nullopt;
}

std::optional<DecodeError> decode(std::span<const uint16_t, kArmBlockWords> w, ArmReport& r) {
  if (auto e = check_block(kArmBlock, w)) return e;
  r.heartbeat = w[kArmHeartbeat - kArmBlock];
  r.acknowledged_sequence = w[kAckSequence - kArmBlock];
  r.controller_state = w[kControllerState - kArmBlock];
  r.fault_code = w[kFaultCode - kArmBlock];
  for (int a = 0; a < kActuators; ++a) {
    r.retraction_mm[a] = static_cast<int16_t>(w[kArmRetraction - kArmBlock + a]);
    r.target_mm[a] = static_cast<int16_t>(w[kArmTarget - kArmBlock + a]);
  }
  return std::nullopt;
}

HostCommand failsafe_command(uint16_t reasons) {
  HostCommand c;
  c.state = SystemState::kFailsafe;
  c.failsafe = true;
  c.failsafe_reasons = reasons;
  c.retraction_mm.fill(kMaxRetractionMm);
  return c;
}

std::string markdown_table() {
  std::string out =
      "| address | mbpoll ref | words | access | type | name | unit | range | meaning |\n"
      "|---:|---:|---:|---|---|---|---|---|---|\n";
  for (const auto& r : registers()) {
    const char* type = r.type == Type::kU16   ? "u16"
                       : r.type == Type::kS16 ? "s16"
                       : r.type == Type::kU32 ? "u32 (hi, lo)"
                                              : "s32 (hi, lo)";
    const char* access = r.access == Access::kHostWrites  ? "host writes"
                         : r.access == Access::kArmWrites ? "arm writes"
                                                          : "read-only";
    char line[1024];
    std::snprintf(line, sizeof line, "| %u | %u | %d | %s | %s | `%.*s` | %.*s | %lld..%lld | %.*s |\n",
                  r.address, r.address + 1u, words(r.type), access, type, static_cast<int>(r.name.size()),
                  r.name.data(), static_cast<int>(r.unit.size()), r.unit.data(), static_cast<long long>(r.min),
                  static_cast<long long>(r.max), static_cast<int>(r.meaning.size()), r.meaning.data());
    out += line;
  }
  return out;
}

}  // namespace tg::modbus_map
