// PTP management messages (IEEE 1588-2008 clause 15) as ptp4l answers them on its Unix domain socket
// (what linuxptp's pmc sends): GET PORT_DATA_SET for the port state, GET TIME_STATUS_NP (a linuxptp
// TLV) for the offset from the master. Big-endian on the wire. Pure: build and parse bytes.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace tg::timing {

inline constexpr uint16_t kMgmtPortDataSet = 0x2004;
inline constexpr uint16_t kMgmtTimeStatusNp = 0xC000;

enum class PortState : uint8_t {
  kUnknown = 0, kInitializing = 1, kFaulty = 2, kDisabled = 3, kListening = 4, kPreMaster = 5,
  kMaster = 6, kPassive = 7, kUncalibrated = 8, kSlave = 9,
};
const char* port_state_name(PortState s);

// A GET request for management_id, from our own port identity, to any port of the local clock.
std::vector<uint8_t> encode_get(uint16_t management_id, uint16_t sequence, uint8_t domain = 0);

struct TimeStatus {
  int64_t master_offset_ns = 0;
  int64_t ingress_time_ns = 0;
  bool gm_present = false;
  std::string gm_identity;  // hex, "aabbcc.fffe.ddeeff"
};

struct ManagementResponse {
  uint16_t sequence = 0;
  uint16_t management_id = 0;
  bool error = false;            // MANAGEMENT_ERROR_STATUS
  std::optional<PortState> port_state;  // PORT_DATA_SET
  std::optional<TimeStatus> time_status;  // TIME_STATUS_NP
};

// nullopt when the bytes are not a well-formed management RESPONSE.
std::optional<ManagementResponse> parse_response(std::span<const uint8_t> bytes);

// Test and fuzz helper: a RESPONSE as ptp4l would send it.
std::vector<uint8_t> encode_response(uint16_t management_id, uint16_t sequence, std::span<const uint8_t> data);

}  // namespace tg::timing
