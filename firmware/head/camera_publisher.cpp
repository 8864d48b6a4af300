#include "firmware/head/camera_publisher.hpp"

#include <spdlog/spdlog.h>

#include "common/clock.hpp"
#include "common/process.hpp"
#include "firmware/camera/camera_chunker.hpp"
#include "proto/channels.hpp"

namespace tg::head {

CameraPublisher::CameraPublisher(Bus& bus, const HeadConfig& config, int64_t head_boot_ns,
                                 std::unique_ptr<camera::CameraSource> source)
    : bus_(bus), config_(config), boot_ns_(head_boot_ns), source_(std::move(source)) {
  status_.driver = source_->driver();
  status_.device = source_->device();
}

CameraStatus CameraPublisher::status() const {
  const std::lock_guard lock(mutex_);
  return status_;
}

void CameraPublisher::run() {
  const std::string channel = channel::camera(config_.head_id);
  const auto& cam = config_.camera;
  const auto period_ns = static_cast<int64_t>(1e9 / cam.rate_hz);
  camera::ImageIdentity id{config_.head_id, boot_ns_, 0, cam.intrinsics, cam.vehicle_from_camera};
  int64_t next_due = 0;
  while (!process::stop_requested()) {
    auto frame = source_->next_frame(100);
    {
      const std::lock_guard lock(mutex_);
      status_.counters = source_->counters();
      status_.device = source_->device();
    }
    if (!frame) continue;
    const int64_t now = clock::monotonic_ns();
    // Publish at the configured rate: a frame is taken when its slot is due (a tenth of a period of
    // slack, so a camera at exactly rate_hz is not decimated by jitter).
    if (now + period_ns / 10 < next_due) {
      const std::lock_guard lock(mutex_);
      ++status_.skipped;
      continue;
    }
    next_due = std::max(next_due + period_ns, now);
    std::string why;
    const auto image = camera::encode_frame(*frame, cam.jpeg, &why);
    if (!image) {
      const std::lock_guard lock(mutex_);
      ++status_.encode_failures;
      status_.last_problem = why;
      continue;
    }
    for (const auto& chunk : camera::chunk_image(*image, *frame, id)) bus_.publish(channel, chunk);
    ++id.frame_id;
    const std::lock_guard lock(mutex_);
    ++status_.published;
    status_.last_image_bytes = static_cast<int64_t>(image->jpeg.size());
    status_.last_published_monotonic_ns = clock::monotonic_ns();
  }
}

}  // namespace tg::head
