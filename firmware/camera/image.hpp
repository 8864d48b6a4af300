// Pixel conversions and JPEG coding for the head's camera path. Pure: bytes in, bytes out.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "firmware/camera/camera_source.hpp"

namespace tg::camera {

// An 8-bit image, 1 (gray) or 3 (RGB) channels, rows tightly packed.
struct Image {
  int width_px = 0;
  int height_px = 0;
  int channels = 3;
  std::vector<uint8_t> pixels;
};

// Bytes a raw frame of this format and size must have (0 for compressed formats).
size_t raw_frame_bytes(PixelFormat format, int width_px, int height_px);

// Converts a driver frame to gray or RGB. Fails (nullopt, reason in why) on a size that does not match
// the format, or an MJPEG frame that does not decode.
std::optional<Image> to_image(const CameraFrame& frame, std::string* why = nullptr);
// YUYV (4:2:2, BT.601 studio range, what USB cameras send) to RGB.
void yuyv_to_rgb(std::span<const uint8_t> yuyv, int width_px, int height_px, uint8_t* rgb);
// Bayer RGGB to RGB, bilinear (edges replicate).
void bayer_rg8_to_rgb(std::span<const uint8_t> raw, int width_px, int height_px, uint8_t* rgb);
// Bayer RGGB to RGB at half the size: each 2x2 cell becomes one pixel (R, mean of the two G, B).
// Four times fewer pixels and no interpolation: what the head does when it downscales anyway.
Image bayer_rg8_to_rgb_half(std::span<const uint8_t> raw, int width_px, int height_px);
// Averages factor x factor blocks (a factor of 1 copies); the size is rounded down.
Image downscale(const Image& in, int factor);

// Baseline JPEG, quality 1-100.
std::vector<uint8_t> encode_jpeg(const Image& image, int quality);
// Decodes baseline or progressive JPEG to gray or RGB; nullopt when it does not decode.
std::optional<Image> decode_jpeg(std::span<const uint8_t> jpeg, std::string* why = nullptr);

}  // namespace tg::camera
