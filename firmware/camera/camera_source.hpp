// The interface every camera driver implements (sim, aravis, v4l2): raw frames with PTP times.
// The head encodes them to JPEG and publishes tg::camera_chunk messages.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace tg::camera {

enum class PixelFormat : uint8_t { kGray8, kRgb8, kBgr8, kYuyv, kMjpeg, kBayerRg8 };

struct CameraFrame {
  int64_t exposure_start_ns = 0;  // PTP time
  int32_t exposure_ns = 0;
  int32_t width_px = 0;
  int32_t height_px = 0;
  PixelFormat format = PixelFormat::kRgb8;
  std::vector<uint8_t> data;      // tightly packed rows (or the compressed stream for kMjpeg)
};

struct CameraCounters {
  int64_t frames = 0;
  int64_t lost = 0;        // frames missing or incomplete (buffer timeouts, missing packets)
  int64_t resent = 0;      // packets recovered by resend (GigE Vision)
  int64_t resend_requests = 0;  // packets asked for again (GigE Vision); more than resent: the camera did not answer
  int64_t malformed = 0;
  int64_t restarts = 0;    // reconnections after the camera disappeared
};

class CameraSource {
 public:
  virtual ~CameraSource() = default;
  virtual std::optional<CameraFrame> next_frame(int timeout_ms) = 0;
  virtual CameraCounters counters() const = 0;
  virtual std::string driver() const = 0;
  virtual std::string device() const = 0;
};

}  // namespace tg::camera
