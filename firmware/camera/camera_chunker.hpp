// The head's camera publication: a frame converted, downscaled to the configured width, JPEG-encoded
// and split into tg::camera_chunk messages that each fit one datagram, with the calibration scaled to
// the published size. Pure.
#pragma once

#include <tg/camera_chunk.hpp>

#include <Eigen/Geometry>

#include <array>
#include <string>
#include <vector>

#include "firmware/camera/image.hpp"

namespace tg::camera {

struct Intrinsics {  // at the camera's native resolution
  double fx_px = 0, fy_px = 0, cx_px = 0, cy_px = 0;
  std::array<double, 5> distortion{};  // k1 k2 p1 p2 k3
};

struct EncoderConfig {
  int quality = 85;
  int max_width_px = 1280;  // frames wider are downscaled by the smallest integer factor that fits
};

struct ImageIdentity {
  std::string head_id;
  int64_t head_boot_ns = 0;
  int64_t frame_id = 0;
  Intrinsics intrinsics;
  Eigen::Isometry3d vehicle_from_camera = Eigen::Isometry3d::Identity();
};

struct EncodedImage {
  std::vector<uint8_t> jpeg;
  int width_px = 0, height_px = 0;
  int downscale = 1;
};

int downscale_factor(int width_px, int max_width_px);
// Converts, downscales and encodes; nullopt (why set) when the frame is unusable.
std::optional<EncodedImage> encode_frame(const CameraFrame& frame, const EncoderConfig& config, std::string* why = nullptr);
std::vector<tg::camera_chunk> chunk_image(const EncodedImage& image, const CameraFrame& frame, const ImageIdentity& id,
                                          int max_bytes = tg::camera_chunk::MAX_BYTES);

}  // namespace tg::camera
