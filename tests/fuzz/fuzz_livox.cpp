// Fuzz target: Livox control frames and point/IMU packets; the packets go through the frame decoder
// (2-byte length prefixed, the first byte of each chunk choosing data or IMU port).
#include <cstddef>
#include <cstdint>

#include "firmware/lidar/livox/livox_decoder.hpp"
#include "firmware/lidar/livox/protocol.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace tg::lidar::livox;
  const std::span<const uint8_t> all(data, size);
  ControlFrame f;
  if (decode(all, f) == FrameError::kNone) {
    parse_broadcast(f.payload);
    parse_handshake(f.payload);
    parse_heartbeat_ack(f.payload);
    parse_extrinsic_ack(f.payload);
    parse_device_info_ack(f.payload);
  }
  LivoxDecoder decoder;
  std::vector<tg::lidar::LidarFrame> frames;
  size_t at = 0;
  int64_t arrival = 1'700'000'000'000'000'000;
  while (at + 3 <= size) {
    const uint16_t port = (data[at] & 1) ? 56002 : 56001;
    const size_t n = std::min<size_t>(data[at + 1] | (data[at + 2] << 8), size - at - 3);
    decoder.add(port, all.subspan(at + 3, n), arrival, frames);
    arrival += 400'000;
    at += 3 + n;
  }
  decoder.flush(frames);
  return 0;
}
