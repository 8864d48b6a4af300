// Fuzz target: PTP management responses as read from ptp4l's socket.
#include <cstddef>
#include <cstdint>

#include "firmware/time/ptp_management.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  tg::timing::parse_response(std::span<const uint8_t>(data, size));
  return 0;
}
