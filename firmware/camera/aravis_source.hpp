// The "aravis" camera driver (GigE Vision through Aravis 0.8): opens the camera by name (device id,
// address, or "<vendor>-<serial>") or by serial number; sets pixel format, exposure, frame rate and
// GVSP packet size; streams with the socket buffer and packet resend as configured (and the packet
// socket optionally disabled, which loopback needs); maps the camera's time stamps to PTP time by
// arrival (ClockMapper); reconnects when the camera vanishes (control lost, or no frame for
// lost_after_ms), counting restarts. Incomplete frames (missing packets) are counted as lost and
// not published; packets recovered by resend are counted.
#pragma once

#include <memory>
#include <string>

#include "firmware/camera/camera_source.hpp"

namespace tg::camera {

struct AravisConfig {
  std::string name;                   // arv_camera_new name; "" with serial "" opens the first camera
  std::string serial;                 // open the camera with this serial number (enumerated)
  std::string pixel_format = "";      // GenICam name, e.g. "Mono8", "RGB8", "BayerRG8"; "" keeps the camera's
  double exposure_us = 0;             // 0 keeps the camera's
  double frame_rate_hz = 0;           // 0 keeps the camera's
  int packet_size_bytes = 0;          // 0: negotiate (arv_camera_gv_auto_packet_size)
  bool socket_buffer_auto = true;     // else a fixed size:
  int socket_buffer_bytes = 8 << 20;
  bool packet_resend = true;
  bool packet_socket = false;         // the packet socket needs CAP_NET_RAW and a real NIC
  int buffers = 8;
  int lost_after_ms = 2000;
  int reconnect_ms = 1000;
};

class AravisSource final : public CameraSource {
 public:
  explicit AravisSource(AravisConfig config);
  ~AravisSource() override;
  std::optional<CameraFrame> next_frame(int timeout_ms) override;
  CameraCounters counters() const override;
  std::string driver() const override { return "aravis"; }
  std::string device() const override;
  bool connected() const;
  std::string last_problem() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tg::camera
