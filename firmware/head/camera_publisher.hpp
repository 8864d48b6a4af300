// The head's camera thread: frames from the camera driver, at most rate_hz of them JPEG-encoded
// (downscaled to the configured width) and published as tg::camera_chunk on TG_CAMERA_<HEAD>; the
// driver's counters and the encoder's failures kept for the device status.
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <string>

#include "common/bus.hpp"
#include "firmware/camera/camera_source.hpp"
#include "firmware/head/head_config.hpp"

namespace tg::head {

struct CameraStatus {
  camera::CameraCounters counters;
  int64_t published = 0;         // images published
  int64_t skipped = 0;           // frames not published to keep rate_hz
  int64_t encode_failures = 0;   // frames that did not convert or encode (counted as malformed)
  int64_t last_image_bytes = 0;
  int64_t last_published_monotonic_ns = 0;
  std::string driver, device, last_problem;
};

class CameraPublisher {
 public:
  CameraPublisher(Bus& bus, const HeadConfig& config, int64_t head_boot_ns, std::unique_ptr<camera::CameraSource> source);
  // The thread body: returns when a stop is requested.
  void run();
  CameraStatus status() const;

 private:
  Bus& bus_;
  const HeadConfig& config_;
  int64_t boot_ns_;
  std::unique_ptr<camera::CameraSource> source_;
  mutable std::mutex mutex_;
  CameraStatus status_;
};

}  // namespace tg::head
