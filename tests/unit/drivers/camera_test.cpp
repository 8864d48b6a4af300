// Camera path: pixel conversions, downscaling, JPEG round trip and bad input, the chunker's split
// and calibration scaling, V4L2 time stamp mapping.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <random>

#include "firmware/camera/camera_chunker.hpp"
#include "firmware/camera/v4l2_source.hpp"

namespace tg::camera {
namespace {

double psnr(const Image& a, const Image& b) {
  double se = 0;
  for (size_t i = 0; i < a.pixels.size(); ++i) se += std::pow(double(a.pixels[i]) - double(b.pixels[i]), 2);
  return 10 * std::log10(255.0 * 255.0 / (se / static_cast<double>(a.pixels.size())));
}

Image gradient(int w, int h, int channels = 3) {
  Image img{w, h, channels, std::vector<uint8_t>(static_cast<size_t>(w * h * channels))};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < channels; ++c)
        img.pixels[static_cast<size_t>((y * w + x) * channels + c)] = static_cast<uint8_t>((x * 255 / w + y * 64 / h + c * 40) % 256);
  return img;
}

TEST(CameraConversions, YuyvStudioRangeToRgb) {
  // Two pixels: white (Y 235) and black (Y 16), no chroma; then a saturated red pair.
  const std::vector<uint8_t> yuyv = {235, 128, 16, 128, 81, 90, 81, 240};
  uint8_t rgb[12];
  yuyv_to_rgb(yuyv, 4, 1, rgb);
  EXPECT_EQ(rgb[0], 255); EXPECT_EQ(rgb[1], 255); EXPECT_EQ(rgb[2], 255);
  EXPECT_EQ(rgb[3], 0); EXPECT_EQ(rgb[4], 0); EXPECT_EQ(rgb[5], 0);
  EXPECT_GT(rgb[6], 240); EXPECT_LT(rgb[7], 15); EXPECT_LT(rgb[8], 15);  // BT.601 red: Y 81, Cb 90, Cr 240
}

TEST(CameraConversions, BayerUniformAndRedOnly) {
  std::vector<uint8_t> raw(16, 100);
  std::vector<uint8_t> rgb(48);
  bayer_rg8_to_rgb(raw, 4, 4, rgb.data());
  for (uint8_t v : rgb) EXPECT_EQ(v, 100);
  // Only the red sites lit (even row, even column).
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) raw[static_cast<size_t>(y * 4 + x)] = (y % 2 == 0 && x % 2 == 0) ? 200 : 0;
  bayer_rg8_to_rgb(raw, 4, 4, rgb.data());
  EXPECT_EQ(rgb[0], 200);  // red site
  EXPECT_EQ(rgb[1], 0);    // no green anywhere
  EXPECT_EQ(rgb[2], 0);
}

TEST(CameraConversions, FrameSizeMustMatchItsFormat) {
  CameraFrame f;
  f.width_px = 4;
  f.height_px = 2;
  f.format = PixelFormat::kRgb8;
  f.data.assign(23, 0);
  std::string why;
  EXPECT_FALSE(to_image(f, &why));
  EXPECT_NE(why.find("expected 24"), std::string::npos) << why;
  f.data.assign(24, 7);
  EXPECT_TRUE(to_image(f));
  f.format = PixelFormat::kBgr8;
  f.data = {1, 2, 3, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  const auto img = to_image(f);
  ASSERT_TRUE(img);
  EXPECT_EQ(img->pixels[0], 3);
  EXPECT_EQ(img->pixels[2], 1);
}

TEST(CameraConversions, DownscaleAveragesBlocks) {
  Image in{4, 2, 1, {0, 10, 20, 30, 40, 50, 60, 70}};
  const Image out = downscale(in, 2);
  ASSERT_EQ(out.width_px, 2);
  ASSERT_EQ(out.height_px, 1);
  EXPECT_EQ(out.pixels[0], 25);  // (0 + 10 + 40 + 50) / 4
  EXPECT_EQ(out.pixels[1], 45);
  EXPECT_EQ(downscale_factor(2448, 1280), 2);
  EXPECT_EQ(downscale_factor(640, 1280), 1);
  EXPECT_EQ(downscale_factor(3840, 1280), 3);
}

TEST(CameraJpeg, RoundTripKeepsTheImage) {
  for (int channels : {1, 3}) {
    const Image img = gradient(320, 240, channels);
    const auto jpeg = encode_jpeg(img, 90);
    ASSERT_GT(jpeg.size(), 100U);
    EXPECT_EQ(jpeg[0], 0xFF);
    EXPECT_EQ(jpeg[1], 0xD8);
    const auto back = decode_jpeg(jpeg);
    ASSERT_TRUE(back);
    EXPECT_EQ(back->width_px, 320);
    EXPECT_EQ(back->channels, channels);
    EXPECT_GT(psnr(img, *back), 30.0);
  }
}

TEST(CameraJpeg, GarbageAndTruncatedJpegDoNotDecodeOrCrash) {
  std::string why;
  EXPECT_FALSE(decode_jpeg(std::vector<uint8_t>(100, 0x42), &why));
  EXPECT_NE(why.find("does not decode"), std::string::npos);
  EXPECT_FALSE(decode_jpeg({}, &why));
  const auto jpeg = encode_jpeg(gradient(64, 64), 80);
  // Truncated: libjpeg pads the missing data (a warning), so it decodes to the full size; no crash.
  const auto cut = decode_jpeg(std::span(jpeg).first(jpeg.size() / 2));
  if (cut) {
    EXPECT_EQ(cut->width_px, 64);
  }
  CameraFrame mjpeg;
  mjpeg.format = PixelFormat::kMjpeg;
  mjpeg.data.assign(50, 0xFF);
  EXPECT_FALSE(to_image(mjpeg));
}

TEST(CameraChunker, SplitsIntoDatagramsAndScalesTheCalibration) {
  CameraFrame f;
  f.width_px = 2448;
  f.height_px = 2048;
  f.format = PixelFormat::kGray8;
  f.exposure_start_ns = 1'700'000'000'000'000'000;
  f.exposure_ns = 2'000'000;
  f.data.resize(static_cast<size_t>(f.width_px * f.height_px));
  std::mt19937 rng(3);  // noise: a large JPEG
  for (auto& b : f.data) b = static_cast<uint8_t>(rng());
  const auto enc = encode_frame(f, EncoderConfig{90, 1280});
  ASSERT_TRUE(enc);
  EXPECT_EQ(enc->downscale, 2);
  EXPECT_EQ(enc->width_px, 1224);
  EXPECT_EQ(enc->height_px, 1024);
  ImageIdentity id{"F1", 5, 42, {2000, 2010, 1223.5, 1023.5, {0.1, -0.2, 0.001, 0.002, 0.03}}, Eigen::Isometry3d::Identity()};
  const auto chunks = chunk_image(*enc, f, id);
  ASSERT_GT(chunks.size(), 1U);
  std::vector<uint8_t> joined;
  for (size_t i = 0; i < chunks.size(); ++i) {
    const auto& c = chunks[i];
    EXPECT_EQ(c.chunk_index, static_cast<int>(i));
    EXPECT_EQ(c.chunk_count, static_cast<int>(chunks.size()));
    EXPECT_LE(c.nbytes, tg::camera_chunk::MAX_BYTES);
    EXPECT_EQ(c.image_bytes, static_cast<int>(enc->jpeg.size()));
    EXPECT_EQ(c.frame_id, 42);
    EXPECT_EQ(c.exposure_start_ns, f.exposure_start_ns);
    EXPECT_DOUBLE_EQ(c.fx_px, 1000);
    EXPECT_DOUBLE_EQ(c.cx_px, 611.5);  // (1223.5 + 0.5) / 2 - 0.5: the centre stays the centre
    EXPECT_DOUBLE_EQ(c.distortion[4], 0.03);
    joined.insert(joined.end(), c.data.begin(), c.data.end());
  }
  EXPECT_EQ(joined, enc->jpeg);
}

TEST(V4l2Time, BufferStampsMapFromMonotonicToPtp) {
  EXPECT_EQ(timeval_ns(12, 345678), 12'345'678'000);
  // Clocks read together: realtime 1.7e18, monotonic 1000 s. A frame stamped at monotonic 999.9 s
  // was 100 ms ago in PTP time.
  const int64_t rt = 1'700'000'000'000'000'000, mono = 1'000'000'000'000;
  EXPECT_EQ(monotonic_to_ptp(999'900'000'000, rt, mono), rt - 100'000'000);
}

}  // namespace
}  // namespace tg::camera

namespace tg::camera {
namespace {

TEST(CameraConversions, BayerHalfSizeBinsEachCell) {
  // One RGGB cell: R 200, G 100 and 50, B 10.
  const std::vector<uint8_t> raw = {200, 100, 50, 10};
  const Image img = bayer_rg8_to_rgb_half(raw, 2, 2);
  ASSERT_EQ(img.width_px, 1);
  EXPECT_EQ(img.pixels[0], 200);
  EXPECT_EQ(img.pixels[1], 75);
  EXPECT_EQ(img.pixels[2], 10);
  // encode_frame takes this path when it downscales a Bayer frame; the calibration follows.
  CameraFrame f;
  f.width_px = 2448;
  f.height_px = 2048;
  f.format = PixelFormat::kBayerRg8;
  f.data.assign(static_cast<size_t>(f.width_px * f.height_px), 128);
  const auto enc = encode_frame(f, EncoderConfig{80, 1280});
  ASSERT_TRUE(enc);
  EXPECT_EQ(enc->downscale, 2);
  EXPECT_EQ(enc->width_px, 1224);
}

}  // namespace
}  // namespace tg::camera
