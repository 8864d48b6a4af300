// Fuzz target: Ouster metadata JSON and lidar packets. The first byte picks what the rest is: a
// metadata document, or lidar packets (2-byte length prefixed) for one of three built-in sensors
// shaped like the real captures (LEGACY 32 beams, RNG15_RFL8_NIR8 128 beams, RNG19 128 beams;
// 1024 columns, 16 per packet), fed to the frame assembler. Seeds: the real files (tg_fuzz_seeds).
#include <cstddef>
#include <cstdint>
#include <string>

#include "firmware/lidar/ouster/frame_assembler.hpp"

namespace {

tg::lidar::ouster::Metadata sensor(int kind) {
  std::string beams_alt, beams_az;
  const int beams = kind == 1 ? 32 : 128;
  const char* profile = kind == 1 ? "LEGACY" : kind == 2 ? "RNG15_RFL8_NIR8" : "RNG19_RFL8_SIG16_NIR16";
  for (int i = 0; i < beams; ++i) {
    beams_alt += (i ? "," : "") + std::to_string(15.0 - 2.0 * i);
    beams_az += (i ? "," : "") + std::to_string((i % 4) * 1.4 - 2.1);
  }
  std::string json = R"({"prod_line":"OS-1-128","lidar_mode":"1024x10","beam_altitude_angles":[)" + beams_alt +
                     R"(],"beam_azimuth_angles":[)" + beams_az + R"(],"data_format":{"pixels_per_column":)" +
                     std::to_string(beams) + R"(,"columns_per_packet":16,"columns_per_frame":1024,"udp_profile_lidar":")" +
                     profile + R"("}})";
  return tg::lidar::ouster::parse_metadata(json);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const uint8_t mode = data[0] % 4;
  if (mode == 0) {
    try {
      tg::lidar::ouster::parse_metadata(std::string_view(reinterpret_cast<const char*>(data + 1), size - 1));
    } catch (const tg::lidar::ouster::MetadataError&) {
    }
    return 0;
  }
  // Prototypes built once (their XYZ tables are the expensive part); each input gets a fresh copy.
  static const tg::lidar::ouster::FrameAssembler legacy(sensor(1)), low_rate(sensor(2)), single(sensor(3));
  tg::lidar::ouster::FrameAssembler assembler(mode == 1 ? legacy : mode == 2 ? low_rate : single);
  std::vector<tg::lidar::ouster::SensorFrame> frames;
  size_t at = 1;
  while (at + 2 <= size) {
    const size_t n = std::min<size_t>(data[at] | (data[at + 1] << 8), size - at - 2);
    assembler.add(std::span<const uint8_t>(data + at + 2, n), frames);
    at += 2 + n;
  }
  assembler.flush(frames);
  return 0;
}
