#include "firmware/camera/camera_chunker.hpp"

#include <algorithm>

#include "common/pose.hpp"

namespace tg::camera {

int downscale_factor(int width_px, int max_width_px) {
  if (max_width_px <= 0 || width_px <= max_width_px) return 1;
  return (width_px + max_width_px - 1) / max_width_px;
}

std::optional<EncodedImage> encode_frame(const CameraFrame& frame, const EncoderConfig& config, std::string* why) {
  EncodedImage out;
  out.downscale = downscale_factor(frame.width_px, config.max_width_px);
  Image small;
  if (frame.format == PixelFormat::kBayerRg8 && out.downscale >= 2 &&
      frame.data.size() == raw_frame_bytes(frame.format, frame.width_px, frame.height_px)) {
    // Demosaic by 2x2 binning straight to half size (a full-size demosaic of 5 MP costs ~4x more),
    // then average what is left of the factor (an odd factor rounds down to the even one below).
    const int rest = std::max(1, out.downscale / 2);
    out.downscale = 2 * rest;
    small = downscale(bayer_rg8_to_rgb_half(frame.data, frame.width_px, frame.height_px), rest);
  } else {
    auto img = to_image(frame, why);
    if (!img) return std::nullopt;
    out.downscale = downscale_factor(img->width_px, config.max_width_px);
    small = downscale(*img, out.downscale);
  }
  if (small.width_px == 0 || small.height_px == 0) {
    if (why) *why = "image too small to downscale";
    return std::nullopt;
  }
  out.width_px = small.width_px;
  out.height_px = small.height_px;
  out.jpeg = encode_jpeg(small, config.quality);
  if (out.jpeg.empty()) {
    if (why) *why = "JPEG encoder failed";
    return std::nullopt;
  }
  return out;
}

std::vector<tg::camera_chunk> chunk_image(const EncodedImage& image, const CameraFrame& frame, const ImageIdentity& id, int max_bytes) {
  const int total = static_cast<int>(image.jpeg.size());
  const int count = std::max(1, (total + max_bytes - 1) / max_bytes);
  std::vector<tg::camera_chunk> chunks(static_cast<size_t>(count));
  // Pixel centres: a block of f native pixels maps to one published pixel.
  const double s = 1.0 / image.downscale;
  for (int c = 0; c < count; ++c) {
    auto& m = chunks[static_cast<size_t>(c)];
    m.exposure_start_ns = frame.exposure_start_ns;
    m.exposure_ns = frame.exposure_ns;
    m.head_id = id.head_id;
    m.head_boot_ns = id.head_boot_ns;
    m.frame_id = id.frame_id;
    m.chunk_index = static_cast<int16_t>(c);
    m.chunk_count = static_cast<int16_t>(count);
    m.image_bytes = total;
    m.width_px = image.width_px;
    m.height_px = image.height_px;
    m.encoding = tg::camera_chunk::ENCODING_JPEG;
    m.fx_px = id.intrinsics.fx_px * s;
    m.fy_px = id.intrinsics.fy_px * s;
    m.cx_px = (id.intrinsics.cx_px + 0.5) * s - 0.5;
    m.cy_px = (id.intrinsics.cy_px + 0.5) * s - 0.5;
    for (int k = 0; k < 5; ++k) m.distortion[k] = id.intrinsics.distortion[static_cast<size_t>(k)];
    pose::to_row_major_3x4(id.vehicle_from_camera, m.veh_from_camera);
    const int first = c * max_bytes;
    const int n = std::clamp(total - first, 0, max_bytes);
    m.nbytes = n;
    m.data.assign(image.jpeg.begin() + first, image.jpeg.begin() + first + n);
  }
  return chunks;
}

}  // namespace tg::camera
