#include "firmware/camera/v4l2_source.hpp"

#include <fcntl.h>
#include <linux/videodev2.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <spdlog/spdlog.h>

#include <cerrno>
#include <cstring>
#include <thread>

#include "common/clock.hpp"

namespace tg::camera {
namespace {

int xioctl(int fd, unsigned long request, void* arg) {
  int r;
  do r = ::ioctl(fd, request, arg);
  while (r == -1 && errno == EINTR);
  return r;
}

}  // namespace

V4l2Source::V4l2Source(V4l2Config config) : config_(std::move(config)) {}
V4l2Source::~V4l2Source() { close_device(); }

void V4l2Source::close_device() {
  if (fd_ < 0) return;
  v4l2_buf_type type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  xioctl(fd_, VIDIOC_STREAMOFF, &type);
  for (auto& [p, n] : maps_) ::munmap(p, n);
  maps_.clear();
  ::close(fd_);
  fd_ = -1;
}

bool V4l2Source::open_device() {
  auto fail = [&](const std::string& what) {
    problem_ = config_.device + ": " + what + ": " + std::strerror(errno);
    close_device();
    return false;
  };
  fd_ = ::open(config_.device.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) return fail("open");
  v4l2_capability cap{};
  if (xioctl(fd_, VIDIOC_QUERYCAP, &cap) != 0) return fail("VIDIOC_QUERYCAP");
  if (!(cap.capabilities & V4L2_CAP_VIDEO_CAPTURE) || !(cap.capabilities & V4L2_CAP_STREAMING)) {
    errno = ENOTSUP;
    return fail("not a streaming capture device");
  }
  v4l2_format fmt{};
  fmt.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  fmt.fmt.pix.width = static_cast<uint32_t>(config_.width_px);
  fmt.fmt.pix.height = static_cast<uint32_t>(config_.height_px);
  fmt.fmt.pix.pixelformat = config_.format == "mjpeg" ? V4L2_PIX_FMT_MJPEG : V4L2_PIX_FMT_YUYV;
  fmt.fmt.pix.field = V4L2_FIELD_NONE;
  if (xioctl(fd_, VIDIOC_S_FMT, &fmt) != 0) return fail("VIDIOC_S_FMT");
  // The driver may grant another size or format: use what it says.
  width_ = static_cast<int>(fmt.fmt.pix.width);
  height_ = static_cast<int>(fmt.fmt.pix.height);
  if (fmt.fmt.pix.pixelformat == V4L2_PIX_FMT_MJPEG) {
    format_ = PixelFormat::kMjpeg;
  } else if (fmt.fmt.pix.pixelformat == V4L2_PIX_FMT_YUYV) {
    format_ = PixelFormat::kYuyv;
  } else {
    errno = ENOTSUP;
    return fail("the device offers neither YUYV nor MJPEG");
  }
  if (width_ != config_.width_px || height_ != config_.height_px) {
    spdlog::warn("v4l2 {}: asked {}x{}, the device gives {}x{}", config_.device, config_.width_px, config_.height_px, width_, height_);
  }
  v4l2_streamparm parm{};
  parm.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  parm.parm.capture.timeperframe.numerator = 1000;
  parm.parm.capture.timeperframe.denominator = static_cast<uint32_t>(config_.frame_rate_hz * 1000);
  xioctl(fd_, VIDIOC_S_PARM, &parm);  // not every driver can: best effort
  v4l2_requestbuffers req{};
  req.count = static_cast<uint32_t>(config_.buffers);
  req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  req.memory = V4L2_MEMORY_MMAP;
  if (xioctl(fd_, VIDIOC_REQBUFS, &req) != 0 || req.count < 2) return fail("VIDIOC_REQBUFS");
  for (uint32_t i = 0; i < req.count; ++i) {
    v4l2_buffer b{};
    b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    b.memory = V4L2_MEMORY_MMAP;
    b.index = i;
    if (xioctl(fd_, VIDIOC_QUERYBUF, &b) != 0) return fail("VIDIOC_QUERYBUF");
    void* p = ::mmap(nullptr, b.length, PROT_READ | PROT_WRITE, MAP_SHARED, fd_, b.m.offset);
    if (p == MAP_FAILED) return fail("mmap");
    maps_.emplace_back(p, b.length);
    if (xioctl(fd_, VIDIOC_QBUF, &b) != 0) return fail("VIDIOC_QBUF");
  }
  v4l2_buf_type type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if (xioctl(fd_, VIDIOC_STREAMON, &type) != 0) return fail("VIDIOC_STREAMON");
  if (was_open_) ++counters_.restarts;
  was_open_ = true;
  last_frame_ns_ = clock::monotonic_ns();
  return true;
}

std::optional<CameraFrame> V4l2Source::next_frame(int timeout_ms) {
  const int64_t now = clock::monotonic_ns();
  if (fd_ < 0) {
    if (now < next_attempt_ns_ || !open_device()) {
      if (now >= next_attempt_ns_) next_attempt_ns_ = now + static_cast<int64_t>(config_.reconnect_ms) * clock::kNsPerMs;
      std::this_thread::sleep_for(std::chrono::milliseconds(std::min(timeout_ms, 50)));
      return std::nullopt;
    }
  }
  pollfd p{fd_, POLLIN, 0};
  if (::poll(&p, 1, timeout_ms) <= 0) {
    if (clock::monotonic_ns() - last_frame_ns_ > static_cast<int64_t>(config_.lost_after_ms) * clock::kNsPerMs) {
      problem_ = config_.device + ": no frame for " + std::to_string(config_.lost_after_ms) + " ms";
      ++counters_.lost;
      close_device();
    }
    return std::nullopt;
  }
  v4l2_buffer b{};
  b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  b.memory = V4L2_MEMORY_MMAP;
  if (xioctl(fd_, VIDIOC_DQBUF, &b) != 0) {
    if (errno == EAGAIN) return std::nullopt;
    problem_ = config_.device + ": VIDIOC_DQBUF: " + std::strerror(errno);  // ENODEV: unplugged
    ++counters_.lost;
    close_device();
    return std::nullopt;
  }
  std::optional<CameraFrame> out;
  if (b.flags & V4L2_BUF_FLAG_ERROR) {
    ++counters_.lost;
  } else if (b.index < maps_.size()) {
    CameraFrame f;
    f.width_px = width_;
    f.height_px = height_;
    f.format = format_;
    const auto* data = static_cast<const uint8_t*>(maps_[b.index].first);
    f.data.assign(data, data + std::min<size_t>(b.bytesused, maps_[b.index].second));
    const int64_t stamp = timeval_ns(b.timestamp.tv_sec, b.timestamp.tv_usec);
    // V4L2 stamps with CLOCK_MONOTONIC (V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC) at the end of capture of
    // the first line for most UVC drivers; older drivers stamp with the realtime clock.
    if ((b.flags & V4L2_BUF_FLAG_TIMESTAMP_MASK) == V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC) {
      f.exposure_start_ns = monotonic_to_ptp(stamp, clock::now_ns(), clock::monotonic_ns());
    } else {
      f.exposure_start_ns = stamp;
    }
    ++counters_.frames;
    last_frame_ns_ = clock::monotonic_ns();
    out = std::move(f);
  }
  xioctl(fd_, VIDIOC_QBUF, &b);
  return out;
}

}  // namespace tg::camera
