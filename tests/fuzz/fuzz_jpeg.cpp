// Fuzz target: MJPEG frames from a USB camera (decode_jpeg), never trusted.
#include <cstddef>
#include <cstdint>

#include "firmware/camera/image.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  tg::camera::decode_jpeg(std::span<const uint8_t>(data, size));
  return 0;
}
