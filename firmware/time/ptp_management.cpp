#include "firmware/time/ptp_management.hpp"

#include <algorithm>
#include <cstdio>

namespace tg::timing {
namespace {

constexpr size_t kHeaderBytes = 34;
constexpr size_t kManagementBytes = 48;  // header + target port identity + hops + action + reserved
constexpr uint8_t kMessageTypeManagement = 0x0D;
constexpr uint8_t kActionGet = 0, kActionResponse = 2;
constexpr uint16_t kTlvManagement = 0x0001, kTlvManagementErrorStatus = 0x0002;

uint16_t be16(std::span<const uint8_t> b, size_t at) { return static_cast<uint16_t>((b[at] << 8) | b[at + 1]); }
uint64_t be64(std::span<const uint8_t> b, size_t at) {
  uint64_t v = 0;
  for (size_t i = 0; i < 8; ++i) v = (v << 8) | b[at + i];
  return v;
}
void put16(uint8_t* v, size_t at, uint16_t x) {
  v[at] = static_cast<uint8_t>(x >> 8);
  v[at + 1] = static_cast<uint8_t>(x);
}

std::vector<uint8_t> message(uint8_t action, uint16_t id, uint16_t sequence, uint8_t domain, std::span<const uint8_t> data) {
  const size_t data_bytes = data.size() + (data.size() & 1);  // TLVs are padded to an even length
  const size_t size = std::min<size_t>(kManagementBytes + 6 + data_bytes, 1024);
  uint8_t m[1024] = {};
  m[0] = kMessageTypeManagement;
  m[1] = 2;  // PTP version 2
  put16(m, 2, static_cast<uint16_t>(size));
  m[4] = domain;
  // sourcePortIdentity (bytes 20-29): ours, any; pmc uses its pid as port number.
  m[29] = 1;
  put16(m, 30, sequence);
  m[32] = 0x04;  // controlField: management
  m[33] = 0x7f;  // logMessageInterval: not applicable
  for (size_t i = 34; i < 44; ++i) m[i] = 0xff;  // targetPortIdentity: all clocks, all ports
  m[44] = 0;     // startingBoundaryHops: the local clock only
  m[45] = 0;
  m[46] = action;
  put16(m, 48, kTlvManagement);
  put16(m, 50, static_cast<uint16_t>(2 + data_bytes));
  put16(m, 52, id);
  for (size_t i = 0; i < data.size() && 54 + i < size; ++i) m[54 + i] = data[i];
  return std::vector<uint8_t>(m, m + size);
}

}  // namespace

const char* port_state_name(PortState s) {
  switch (s) {
    case PortState::kInitializing: return "INITIALIZING";
    case PortState::kFaulty: return "FAULTY";
    case PortState::kDisabled: return "DISABLED";
    case PortState::kListening: return "LISTENING";
    case PortState::kPreMaster: return "PRE_MASTER";
    case PortState::kMaster: return "MASTER";
    case PortState::kPassive: return "PASSIVE";
    case PortState::kUncalibrated: return "UNCALIBRATED";
    case PortState::kSlave: return "SLAVE";
    default: return "UNKNOWN";
  }
}

std::vector<uint8_t> encode_get(uint16_t id, uint16_t sequence, uint8_t domain) {
  return message(kActionGet, id, sequence, domain, {});
}

std::vector<uint8_t> encode_response(uint16_t id, uint16_t sequence, std::span<const uint8_t> data) {
  return message(kActionResponse, id, sequence, 0, data);
}

std::optional<ManagementResponse> parse_response(std::span<const uint8_t> b) {
  if (b.size() < kManagementBytes + 6) return std::nullopt;
  if ((b[0] & 0x0f) != kMessageTypeManagement || (b[1] & 0x0f) != 2) return std::nullopt;
  const size_t length = be16(b, 2);
  if (length < kManagementBytes + 6 || length > b.size()) return std::nullopt;
  if ((b[46] & 0x0f) != kActionResponse) return std::nullopt;
  ManagementResponse r;
  r.sequence = be16(b, 30);
  const uint16_t tlv = be16(b, 48);
  const size_t tlv_length = be16(b, 50);
  if (kManagementBytes + 4 + tlv_length > length || tlv_length < 2) return std::nullopt;
  r.management_id = be16(b, 52);
  const auto data = b.subspan(54, tlv_length - 2);
  if (tlv == kTlvManagementErrorStatus) {
    // managementErrorId comes first there, then the id.
    r.error = true;
    if (data.size() >= 2) r.management_id = be16(b, 54);
    return r;
  }
  if (tlv != kTlvManagement) return std::nullopt;
  if (r.management_id == kMgmtPortDataSet) {
    if (data.size() < 11) return std::nullopt;
    const uint8_t state = data[10];
    r.port_state = state <= 9 ? static_cast<PortState>(state) : PortState::kUnknown;
  } else if (r.management_id == kMgmtTimeStatusNp) {
    // master_offset i64, ingress_time i64, cumulativeScaledRateOffset i32, scaledLastGmPhaseChange
    // i32, gmTimeBaseIndicator u16, lastGmPhaseChange 12 B, gmPresent i32, gmIdentity 8 B.
    if (data.size() < 50) return std::nullopt;
    TimeStatus t;
    t.master_offset_ns = static_cast<int64_t>(be64(data, 0));
    t.ingress_time_ns = static_cast<int64_t>(be64(data, 8));
    t.gm_present = (data[38] | data[39] | data[40] | data[41]) != 0;
    char id[32];
    std::snprintf(id, sizeof id, "%02x%02x%02x.%02x%02x.%02x%02x%02x", data[42], data[43], data[44], data[45], data[46],
                  data[47], data[48], data[49]);
    t.gm_identity = id;
    r.time_status = t;
  }
  return r;
}

}  // namespace tg::timing
