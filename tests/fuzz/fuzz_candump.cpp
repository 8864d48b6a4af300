// Fuzz target: candump -L lines, and the odometry decoder fed with whatever parses.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "firmware/can/candump.hpp"
#include "firmware/can/odometry_decoder.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace tg::can;
  OdometryLayout layout;
  layout.pulses = {0x181, false, 0, 32, true, false, 1.0, 0.0, true};
  layout.speed = {0x181, false, 32, 16, false, true, 0.001, 0.0, true};  // Motorola, signed
  layout.direction = {0x181, false, 48, 2, true, false, 1.0, 0.0, true};
  OdometryDecoder decoder(layout);
  std::string_view text(reinterpret_cast<const char*>(data), size);
  while (!text.empty()) {
    const size_t nl = text.find('\n');
    const auto line = text.substr(0, nl);
    if (auto f = parse_candump_line(line)) {
      f->id = f->id & 0x1 ? 0x181 : f->id;  // steer half of the frames into the layout
      decoder.add(*f);
      classify_error(*f);
    }
    if (nl == std::string_view::npos) break;
    text.remove_prefix(nl + 1);
  }
  return 0;
}
