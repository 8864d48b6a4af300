#include "firmware/camera/aravis_source.hpp"

#include <arv.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <cstring>
#include <thread>

#include "common/clock.hpp"
#include "firmware/time/clock_mapper.hpp"

namespace tg::camera {
namespace {

std::optional<PixelFormat> from_arv(ArvPixelFormat f) {
  switch (f) {
    case ARV_PIXEL_FORMAT_MONO_8: return PixelFormat::kGray8;
    case ARV_PIXEL_FORMAT_RGB_8_PACKED: return PixelFormat::kRgb8;
    case ARV_PIXEL_FORMAT_BGR_8_PACKED: return PixelFormat::kBgr8;
    case ARV_PIXEL_FORMAT_BAYER_RG_8: return PixelFormat::kBayerRg8;
    case ARV_PIXEL_FORMAT_YUV_422_YUYV_PACKED: return PixelFormat::kYuyv;
    default: return std::nullopt;
  }
}

std::string take(GError*& e) {
  std::string s = e ? e->message : "";
  if (e) g_clear_error(&e);
  return s;
}

}  // namespace

struct AravisSource::Impl {
  AravisConfig config;
  ArvCamera* camera = nullptr;
  ArvStream* stream = nullptr;
  std::atomic<bool> control_lost{false};
  bool was_connected = false;
  int64_t last_frame_ns = 0, next_attempt_ns = 0;
  double exposure_us = 0;
  std::string device_name, problem;
  CameraCounters counters;
  uint64_t resent_base = 0, requests_base = 0;
  timing::ClockMapper clock;

  static void on_control_lost(ArvDevice*, gpointer self) { static_cast<Impl*>(self)->control_lost = true; }

  void close() {
    if (camera != nullptr) {
      GError* e = nullptr;
      arv_camera_stop_acquisition(camera, &e);
      take(e);
    }
    if (stream != nullptr) {
      add_stream_statistics();
      g_object_unref(stream);
      stream = nullptr;
    }
    if (camera != nullptr) g_object_unref(camera);
    camera = nullptr;
  }

  void add_stream_statistics() {
    if (stream == nullptr) return;
    resent_base += arv_stream_get_info_uint64_by_name(stream, "n_resent_packets");
    requests_base += arv_stream_get_info_uint64_by_name(stream, "n_resend_requests");
  }

  std::string resolve_name() {
    if (config.serial.empty()) return config.name;
    arv_update_device_list();
    for (unsigned i = 0; i < arv_get_n_devices(); ++i) {
      const char* serial = arv_get_device_serial_nbr(i);
      if (serial != nullptr && config.serial == serial) return arv_get_device_id(i);
    }
    return {};
  }

  bool open() {
    GError* e = nullptr;
    const std::string name = resolve_name();
    if (!config.serial.empty() && name.empty()) {
      problem = "no camera with serial " + config.serial;
      return false;
    }
    camera = arv_camera_new(name.empty() ? nullptr : name.c_str(), &e);
    if (camera == nullptr) {
      problem = "cannot open camera '" + name + "': " + take(e);
      return false;
    }
    auto check = [&](const char* what) {
      if (e == nullptr) return true;
      problem = std::string(what) + ": " + take(e);
      return false;
    };
    auto text = [](const char* t) { return std::string(t != nullptr ? t : "?"); };
    device_name = text(arv_camera_get_model_name(camera, nullptr)) + " " + text(arv_camera_get_device_serial_number(camera, nullptr));
    if (!config.pixel_format.empty()) {
      arv_camera_set_pixel_format_from_string(camera, config.pixel_format.c_str(), &e);
      if (!check("pixel format")) return false;
    }
    if (config.exposure_us > 0) {
      arv_camera_set_exposure_time(camera, config.exposure_us, &e);
      if (!check("exposure")) return false;
    }
    exposure_us = arv_camera_get_exposure_time(camera, &e);
    take(e);
    if (config.frame_rate_hz > 0) {
      arv_camera_set_frame_rate(camera, config.frame_rate_hz, &e);
      if (!check("frame rate")) return false;
    }
    if (arv_camera_is_gv_device(camera)) {
      if (config.packet_size_bytes > 0) {
        arv_camera_gv_set_packet_size(camera, config.packet_size_bytes, &e);
      } else {
        arv_camera_gv_auto_packet_size(camera, &e);
      }
      if (!check("packet size")) return false;
      if (!config.packet_socket) arv_camera_gv_set_stream_options(camera, ARV_GV_STREAM_OPTION_PACKET_SOCKET_DISABLED);
    }
    stream = arv_camera_create_stream(camera, nullptr, nullptr, &e);
    if (stream == nullptr) {
      problem = "cannot create stream: " + take(e);
      return false;
    }
    if (ARV_IS_GV_STREAM(stream)) {
      g_object_set(stream, "socket-buffer",
                   config.socket_buffer_auto ? ARV_GV_STREAM_SOCKET_BUFFER_AUTO : ARV_GV_STREAM_SOCKET_BUFFER_FIXED,
                   "socket-buffer-size", config.socket_buffer_bytes, "packet-resend",
                   config.packet_resend ? ARV_GV_STREAM_PACKET_RESEND_ALWAYS : ARV_GV_STREAM_PACKET_RESEND_NEVER, nullptr);
    }
    const guint payload = arv_camera_get_payload(camera, &e);
    if (!check("payload")) return false;
    for (int i = 0; i < config.buffers; ++i) arv_stream_push_buffer(stream, arv_buffer_new_allocate(payload));
    control_lost = false;
    g_signal_connect(arv_camera_get_device(camera), "control-lost", G_CALLBACK(&Impl::on_control_lost), this);
    arv_camera_set_acquisition_mode(camera, ARV_ACQUISITION_MODE_CONTINUOUS, &e);
    take(e);
    arv_camera_start_acquisition(camera, &e);
    if (!check("start acquisition")) return false;
    if (was_connected) ++counters.restarts;
    was_connected = true;
    last_frame_ns = clock::monotonic_ns();
    clock = timing::ClockMapper();  // the camera may have rebooted: its clock starts again
    spdlog::info("aravis: streaming from {} ({} B frames)", device_name, payload);
    return true;
  }
};

AravisSource::AravisSource(AravisConfig config) : impl_(std::make_unique<Impl>()) { impl_->config = std::move(config); }

AravisSource::~AravisSource() { impl_->close(); }

std::string AravisSource::device() const {
  return impl_->device_name.empty() ? (impl_->config.serial.empty() ? impl_->config.name : impl_->config.serial) : impl_->device_name;
}

bool AravisSource::connected() const { return impl_->stream != nullptr; }
std::string AravisSource::last_problem() const { return impl_->problem; }

CameraCounters AravisSource::counters() const {
  CameraCounters c = impl_->counters;
  uint64_t resent = 0, requests = 0;
  if (impl_->stream != nullptr) {
    resent = arv_stream_get_info_uint64_by_name(impl_->stream, "n_resent_packets");
    requests = arv_stream_get_info_uint64_by_name(impl_->stream, "n_resend_requests");
  }
  c.resent = static_cast<int64_t>(impl_->resent_base + resent);
  c.resend_requests = static_cast<int64_t>(impl_->requests_base + requests);
  return c;
}

std::optional<CameraFrame> AravisSource::next_frame(int timeout_ms) {
  Impl& s = *impl_;
  const int64_t now = clock::monotonic_ns();
  if (s.stream == nullptr) {
    if (now < s.next_attempt_ns) {
      std::this_thread::sleep_for(std::chrono::milliseconds(std::min(timeout_ms, 50)));
      return std::nullopt;
    }
    if (!s.open()) {
      spdlog::warn("aravis: {}", s.problem);
      s.close();
      s.next_attempt_ns = now + static_cast<int64_t>(s.config.reconnect_ms) * clock::kNsPerMs;
      return std::nullopt;
    }
  }
  ArvBuffer* buffer = arv_stream_timeout_pop_buffer(s.stream, static_cast<guint64>(timeout_ms) * 1000);
  if (buffer == nullptr) {
    const bool silent = clock::monotonic_ns() - s.last_frame_ns > static_cast<int64_t>(s.config.lost_after_ms) * clock::kNsPerMs;
    if (s.control_lost || silent) {
      s.problem = s.control_lost ? "camera control lost" : "no frame for " + std::to_string(s.config.lost_after_ms) + " ms";
      spdlog::warn("aravis: {}; reconnecting", s.problem);
      ++s.counters.lost;
      s.close();
      s.next_attempt_ns = clock::monotonic_ns() + static_cast<int64_t>(s.config.reconnect_ms) * clock::kNsPerMs;
    }
    return std::nullopt;
  }
  std::optional<CameraFrame> out;
  if (arv_buffer_get_status(buffer) != ARV_BUFFER_STATUS_SUCCESS) {
    ++s.counters.lost;  // missing packets (not recovered), timeout, aborted: the frame is incomplete
    s.problem = "incomplete frame (buffer status " + std::to_string(static_cast<int>(arv_buffer_get_status(buffer))) + ")";
  } else {
    const auto format = from_arv(arv_buffer_get_image_pixel_format(buffer));
    size_t size = 0;
    const auto* data = static_cast<const uint8_t*>(arv_buffer_get_data(buffer, &size));
    if (!format) {
      ++s.counters.malformed;
      s.problem = "pixel format not supported by the head";
    } else {
      CameraFrame f;
      f.width_px = arv_buffer_get_image_width(buffer);
      f.height_px = arv_buffer_get_image_height(buffer);
      f.format = *format;
      f.exposure_ns = static_cast<int32_t>(s.exposure_us * 1000);
      // The camera stamps the frame on its own clock; the system time stamp is when Aravis got it.
      const auto cam_ns = static_cast<int64_t>(arv_buffer_get_timestamp(buffer));
      const auto sys_ns = static_cast<int64_t>(arv_buffer_get_system_timestamp(buffer));
      f.exposure_start_ns = cam_ns != 0 ? s.clock.map(cam_ns, sys_ns != 0 ? sys_ns : clock::now_ns()) : sys_ns;
      f.data.assign(data, data + size);
      ++s.counters.frames;
      s.last_frame_ns = clock::monotonic_ns();
      out = std::move(f);
    }
  }
  arv_stream_push_buffer(s.stream, buffer);
  return out;
}

}  // namespace tg::camera
