// Fuzz target: every LCM type of proto/ decoded from the same bytes, as a subscriber would (the
// first byte picks the type). LCM's generated decoders trust array lengths from the message; this
// checks that hostile lengths are refused, not allocated or read beyond the buffer.
#include <tg/arm_state.hpp>
#include <tg/camera_chunk.hpp>
#include <tg/device_status.hpp>
#include <tg/heartbeat.hpp>
#include <tg/lidar_chunk.hpp>
#include <tg/obstacle.hpp>
#include <tg/obstacle_list.hpp>
#include <tg/odometry.hpp>
#include <tg/risk_decision.hpp>

#include <cstddef>
#include <cstdint>

namespace {

// As common/bus.hpp does: a decoder that throws is a malformed message.
template <class Msg>
void decode(const uint8_t* data, size_t size) {
  Msg m;
  try {
    m.decode(data, 0, static_cast<int>(size));
  } catch (const std::exception&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1 || size > (1 << 20)) return 0;
  const uint8_t which = data[0] % 9;
  ++data;
  --size;
  switch (which) {
    case 0: decode<tg::lidar_chunk>(data, size); break;
    case 1: decode<tg::camera_chunk>(data, size); break;
    case 2: decode<tg::odometry>(data, size); break;
    case 3: decode<tg::arm_state>(data, size); break;
    case 4: decode<tg::heartbeat>(data, size); break;
    case 5: decode<tg::device_status>(data, size); break;
    case 6: decode<tg::obstacle>(data, size); break;
    case 7: decode<tg::obstacle_list>(data, size); break;
    default: decode<tg::risk_decision>(data, size); break;
  }
  return 0;
}
