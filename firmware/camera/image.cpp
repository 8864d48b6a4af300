#include "firmware/camera/image.hpp"

#include <jpeglib.h>

#include <algorithm>
#include <csetjmp>
#include <cstdio>
#include <cstdlib>

namespace tg::camera {
namespace {

uint8_t clamp8(int v) { return static_cast<uint8_t>(std::clamp(v, 0, 255)); }

// libjpeg reports errors through a callback that must not return: jump back to the caller.
struct JpegError {
  jpeg_error_mgr mgr;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
};

void on_jpeg_error(j_common_ptr info) {
  auto* err = reinterpret_cast<JpegError*>(info->err);
  (*info->err->format_message)(info, err->message);
  std::longjmp(err->jump, 1);
}

void on_jpeg_message(j_common_ptr, int) {}  // warnings (corrupt data recovered) are not fatal

}  // namespace

size_t raw_frame_bytes(PixelFormat f, int w, int h) {
  const auto px = static_cast<size_t>(w) * static_cast<size_t>(h);
  switch (f) {
    case PixelFormat::kGray8: case PixelFormat::kBayerRg8: return px;
    case PixelFormat::kRgb8: case PixelFormat::kBgr8: return 3 * px;
    case PixelFormat::kYuyv: return 2 * px;
    case PixelFormat::kMjpeg: return 0;
  }
  return 0;
}

void yuyv_to_rgb(std::span<const uint8_t> yuyv, int w, int h, uint8_t* rgb) {
  const size_t pairs = static_cast<size_t>(w) * static_cast<size_t>(h) / 2;
  for (size_t i = 0; i < pairs; ++i) {
    const uint8_t* q = &yuyv[4 * i];
    const int u = q[1] - 128, v = q[3] - 128;
    for (int k = 0; k < 2; ++k) {
      // BT.601, studio range (Y 16-235), fixed point / 256.
      const int c = 298 * (q[2 * k] - 16);
      uint8_t* o = rgb + 6 * i + 3 * static_cast<size_t>(k);
      o[0] = clamp8((c + 409 * v + 128) >> 8);
      o[1] = clamp8((c - 100 * u - 208 * v + 128) >> 8);
      o[2] = clamp8((c + 516 * u + 128) >> 8);
    }
  }
}

void bayer_rg8_to_rgb(std::span<const uint8_t> raw, int w, int h, uint8_t* rgb) {
  // Mirror at the edges (x = -1 reads x = 1): keeps the colour-filter parity, which clamping breaks.
  auto at = [&](int x, int y) -> int {
    x = x < 0 ? -x : (x >= w ? 2 * w - 2 - x : x);
    y = y < 0 ? -y : (y >= h ? 2 * h - 2 - y : y);
    x = std::clamp(x, 0, w - 1);
    y = std::clamp(y, 0, h - 1);
    return raw[static_cast<size_t>(y) * static_cast<size_t>(w) + static_cast<size_t>(x)];
  };
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const bool even_row = (y & 1) == 0, even_col = (x & 1) == 0;
      int r, g, b;
      const int cross = (at(x - 1, y) + at(x + 1, y) + at(x, y - 1) + at(x, y + 1)) / 4;
      const int diag = (at(x - 1, y - 1) + at(x + 1, y - 1) + at(x - 1, y + 1) + at(x + 1, y + 1)) / 4;
      if (even_row && even_col) {         // R
        r = at(x, y); g = cross; b = diag;
      } else if (!even_row && !even_col) { // B
        b = at(x, y); g = cross; r = diag;
      } else if (even_row) {              // G on a red row
        g = at(x, y); r = (at(x - 1, y) + at(x + 1, y)) / 2; b = (at(x, y - 1) + at(x, y + 1)) / 2;
      } else {                            // G on a blue row
        g = at(x, y); b = (at(x - 1, y) + at(x + 1, y)) / 2; r = (at(x, y - 1) + at(x, y + 1)) / 2;
      }
      uint8_t* o = rgb + 3 * (static_cast<size_t>(y) * static_cast<size_t>(w) + static_cast<size_t>(x));
      o[0] = static_cast<uint8_t>(r);
      o[1] = static_cast<uint8_t>(g);
      o[2] = static_cast<uint8_t>(b);
    }
  }
}

std::optional<Image> to_image(const CameraFrame& f, std::string* why) {
  auto fail = [&](const std::string& reason) -> std::optional<Image> {
    if (why) *why = reason;
    return std::nullopt;
  };
  if (f.format == PixelFormat::kMjpeg) return decode_jpeg(f.data, why);
  if (f.width_px <= 0 || f.height_px <= 0 || f.width_px > 16384 || f.height_px > 16384) return fail("image size out of range");
  const size_t need = raw_frame_bytes(f.format, f.width_px, f.height_px);
  if (f.data.size() != need) {
    return fail("frame of " + std::to_string(f.data.size()) + " B, expected " + std::to_string(need) + " for " +
                std::to_string(f.width_px) + "x" + std::to_string(f.height_px));
  }
  Image img;
  img.width_px = f.width_px;
  img.height_px = f.height_px;
  const size_t px = static_cast<size_t>(f.width_px) * static_cast<size_t>(f.height_px);
  switch (f.format) {
    case PixelFormat::kGray8:
      img.channels = 1;
      img.pixels = f.data;
      break;
    case PixelFormat::kRgb8:
      img.pixels = f.data;
      break;
    case PixelFormat::kBgr8:
      img.pixels.resize(3 * px);
      for (size_t i = 0; i < px; ++i) {
        img.pixels[3 * i] = f.data[3 * i + 2];
        img.pixels[3 * i + 1] = f.data[3 * i + 1];
        img.pixels[3 * i + 2] = f.data[3 * i];
      }
      break;
    case PixelFormat::kYuyv:
      if (f.width_px % 2 != 0) return fail("YUYV needs an even width");
      img.pixels.resize(3 * px);
      yuyv_to_rgb(f.data, f.width_px, f.height_px, img.pixels.data());
      break;
    case PixelFormat::kBayerRg8:
      img.pixels.resize(3 * px);
      bayer_rg8_to_rgb(f.data, f.width_px, f.height_px, img.pixels.data());
      break;
    case PixelFormat::kMjpeg: break;
  }
  return img;
}

Image bayer_rg8_to_rgb_half(std::span<const uint8_t> raw, int w, int h) {
  Image out;
  out.channels = 3;
  out.width_px = w / 2;
  out.height_px = h / 2;
  out.pixels.resize(static_cast<size_t>(out.width_px) * static_cast<size_t>(out.height_px) * 3);
  for (int y = 0; y < out.height_px; ++y) {
    const uint8_t* even = &raw[static_cast<size_t>(2 * y) * static_cast<size_t>(w)];
    const uint8_t* odd = even + w;
    uint8_t* o = &out.pixels[static_cast<size_t>(y) * static_cast<size_t>(out.width_px) * 3];
    for (int x = 0; x < out.width_px; ++x, o += 3) {
      o[0] = even[2 * x];
      o[1] = static_cast<uint8_t>((even[2 * x + 1] + odd[2 * x] + 1) / 2);
      o[2] = odd[2 * x + 1];
    }
  }
  return out;
}

Image downscale(const Image& in, int factor) {
  if (factor <= 1) return in;
  Image out;
  out.channels = in.channels;
  out.width_px = in.width_px / factor;
  out.height_px = in.height_px / factor;
  out.pixels.resize(static_cast<size_t>(out.width_px) * static_cast<size_t>(out.height_px) * static_cast<size_t>(in.channels));
  const int c = in.channels;
  const int area = factor * factor;
  std::vector<int> acc(static_cast<size_t>(out.width_px) * static_cast<size_t>(c));
  for (int oy = 0; oy < out.height_px; ++oy) {
    std::fill(acc.begin(), acc.end(), 0);
    for (int dy = 0; dy < factor; ++dy) {
      const uint8_t* row = &in.pixels[static_cast<size_t>(oy * factor + dy) * static_cast<size_t>(in.width_px) * static_cast<size_t>(c)];
      for (int ox = 0; ox < out.width_px; ++ox) {
        const uint8_t* p = row + static_cast<size_t>(ox * factor * c);
        int* a = &acc[static_cast<size_t>(ox * c)];
        for (int dx = 0; dx < factor; ++dx)
          for (int k = 0; k < c; ++k) a[k] += p[dx * c + k];
      }
    }
    uint8_t* o = &out.pixels[static_cast<size_t>(oy) * static_cast<size_t>(out.width_px) * static_cast<size_t>(c)];
    for (size_t i = 0; i < acc.size(); ++i) o[i] = static_cast<uint8_t>((acc[i] + area / 2) / area);
  }
  return out;
}

std::vector<uint8_t> encode_jpeg(const Image& image, int quality) {
  jpeg_compress_struct info{};
  JpegError err{};
  info.err = jpeg_std_error(&err.mgr);
  err.mgr.error_exit = on_jpeg_error;
  unsigned char* buffer = nullptr;
  unsigned long size = 0;
  if (setjmp(err.jump) != 0) {
    jpeg_destroy_compress(&info);
    std::free(buffer);
    return {};
  }
  jpeg_create_compress(&info);
  jpeg_mem_dest(&info, &buffer, &size);
  info.image_width = static_cast<JDIMENSION>(image.width_px);
  info.image_height = static_cast<JDIMENSION>(image.height_px);
  info.input_components = image.channels;
  info.in_color_space = image.channels == 1 ? JCS_GRAYSCALE : JCS_RGB;
  jpeg_set_defaults(&info);
  jpeg_set_quality(&info, std::clamp(quality, 1, 100), TRUE);
  info.dct_method = JDCT_IFAST;  // a few tenths of a dB for ~20 % less time per frame on the head
  jpeg_start_compress(&info, TRUE);
  const size_t stride = static_cast<size_t>(image.width_px) * static_cast<size_t>(image.channels);
  while (info.next_scanline < info.image_height) {
    JSAMPROW row = const_cast<JSAMPROW>(&image.pixels[info.next_scanline * stride]);
    jpeg_write_scanlines(&info, &row, 1);
  }
  jpeg_finish_compress(&info);
  jpeg_destroy_compress(&info);
  std::vector<uint8_t> out(buffer, buffer + size);
  std::free(buffer);
  return out;
}

std::optional<Image> decode_jpeg(std::span<const uint8_t> jpeg, std::string* why) {
  jpeg_decompress_struct info{};
  JpegError err{};
  info.err = jpeg_std_error(&err.mgr);
  err.mgr.error_exit = on_jpeg_error;
  err.mgr.emit_message = on_jpeg_message;
  Image img;
  if (setjmp(err.jump) != 0) {
    if (why) *why = std::string("JPEG does not decode: ") + err.message;
    jpeg_destroy_decompress(&info);
    return std::nullopt;
  }
  jpeg_create_decompress(&info);
  jpeg_mem_src(&info, jpeg.data(), static_cast<unsigned long>(jpeg.size()));
  jpeg_read_header(&info, TRUE);
  // Refuse absurd sizes before allocating (a corrupt or hostile header).
  if (info.image_width == 0 || info.image_height == 0 || info.image_width > 16384 || info.image_height > 16384) {
    if (why) *why = "JPEG size out of range";
    jpeg_destroy_decompress(&info);
    return std::nullopt;
  }
  info.out_color_space = info.num_components == 1 ? JCS_GRAYSCALE : JCS_RGB;
  jpeg_start_decompress(&info);
  img.width_px = static_cast<int>(info.output_width);
  img.height_px = static_cast<int>(info.output_height);
  img.channels = static_cast<int>(info.output_components);
  const size_t stride = static_cast<size_t>(img.width_px) * static_cast<size_t>(img.channels);
  img.pixels.resize(stride * static_cast<size_t>(img.height_px));
  while (info.output_scanline < info.output_height) {
    JSAMPROW row = &img.pixels[info.output_scanline * stride];
    jpeg_read_scanlines(&info, &row, 1);
  }
  jpeg_finish_decompress(&info);
  jpeg_destroy_decompress(&info);
  return img;
}

}  // namespace tg::camera
