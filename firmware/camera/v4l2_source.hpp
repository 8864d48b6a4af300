// The "v4l2" camera driver (USB/MIPI cameras through Video4Linux2): format negotiation (YUYV or
// MJPEG at the requested size and rate, whatever the driver grants is used and reported), mmap
// streaming, and buffer time stamps mapped from CLOCK_MONOTONIC (what V4L2 stamps with) to PTP time.
// A device that disappears (ENODEV on dequeue, or no frame for lost_after_ms) is reopened, counted.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "firmware/camera/camera_source.hpp"

namespace tg::camera {

struct V4l2Config {
  std::string device = "/dev/video0";
  std::string format = "yuyv";  // yuyv, mjpeg
  int width_px = 1280, height_px = 720;
  double frame_rate_hz = 10;
  int buffers = 4;
  int lost_after_ms = 2000;
  int reconnect_ms = 1000;
};

// Maps a CLOCK_MONOTONIC time stamp to PTP (realtime) time, given a pair of clock readings taken
// together; a step of the realtime clock between frames changes the pair, not the frames' order.
inline int64_t monotonic_to_ptp(int64_t monotonic_ns, int64_t realtime_now_ns, int64_t monotonic_now_ns) {
  return monotonic_ns + (realtime_now_ns - monotonic_now_ns);
}
// V4L2 buffer time stamp (struct timeval) to ns.
inline int64_t timeval_ns(int64_t tv_sec, int64_t tv_usec) { return tv_sec * 1'000'000'000 + tv_usec * 1000; }

class V4l2Source final : public CameraSource {
 public:
  explicit V4l2Source(V4l2Config config);
  ~V4l2Source() override;
  std::optional<CameraFrame> next_frame(int timeout_ms) override;
  CameraCounters counters() const override { return counters_; }
  std::string driver() const override { return "v4l2"; }
  std::string device() const override { return config_.device; }
  const std::string& last_problem() const { return problem_; }

 private:
  bool open_device();
  void close_device();
  V4l2Config config_;
  int fd_ = -1;
  int width_ = 0, height_ = 0;
  PixelFormat format_ = PixelFormat::kYuyv;
  std::vector<std::pair<void*, size_t>> maps_;
  bool was_open_ = false;
  int64_t last_frame_ns_ = 0, next_attempt_ns_ = 0;
  std::string problem_;
  CameraCounters counters_;
};

}  // namespace tg::camera
