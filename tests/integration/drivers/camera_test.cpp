// The aravis camera driver against arv-fake-gv-camera-0.8, a real GigE Vision device on loopback
// (packet socket disabled, socket buffer auto), in a network namespace of its own: streaming with
// PTP time stamps, packet loss with and without resend, the camera vanishing and coming back; and the
// v4l2 capture test, which needs a video device this machine does not have.
#include <gtest/gtest.h>

#include <dirent.h>

#include <csignal>
#include <fstream>
#include <map>
#include <mutex>

#include <tg/camera_chunk.hpp>
#include <tg/device_status.hpp>

#include "common/bus.hpp"
#include "firmware/camera/image.hpp"

#include "common/clock.hpp"
#include "firmware/camera/aravis_source.hpp"
#include "firmware/camera/v4l2_source.hpp"
#include "tests/support/child_process.hpp"
#include "tests/support/test_env.hpp"

namespace tg::camera {
namespace {

using namespace std::chrono_literals;

const char* kFake = "/usr/bin/arv-fake-gv-camera-0.8";

std::unique_ptr<test::ChildProcess> fake_camera(const std::string& dir, int lost_per_thousand = 0) {
  std::vector<std::string> argv{kFake, "-i", "127.0.0.1", "-s", "TG0001"};
  if (lost_per_thousand > 0) {
    argv.push_back("-r");
    argv.push_back(std::to_string(lost_per_thousand));
  }
  auto p = std::make_unique<test::ChildProcess>(argv, dir + "/fake-camera");
  std::this_thread::sleep_for(300ms);  // it binds its GVCP port
  return p;
}

AravisConfig config() {
  AravisConfig c;
  c.name = "127.0.0.1";
  c.packet_socket = false;
  c.socket_buffer_auto = true;
  c.frame_rate_hz = 20;
  c.lost_after_ms = 1000;
  c.reconnect_ms = 300;
  return c;
}

std::vector<CameraFrame> collect(AravisSource& s, size_t n, std::chrono::milliseconds limit) {
  std::vector<CameraFrame> out;
  const auto end = std::chrono::steady_clock::now() + limit;
  while (out.size() < n && std::chrono::steady_clock::now() < end)
    if (auto f = s.next_frame(200)) out.push_back(std::move(*f));
  return out;
}

#define REQUIRE_FAKE_CAMERA()                                                                 \
  if (!test::exists(kFake)) GTEST_SKIP() << kFake << " not installed (package aravis-tools)"

TEST(AravisFakeCamera, StreamsFramesStampedInPtpTime) {
  REQUIRE_FAKE_CAMERA();
  const std::string dir = test::temp_dir("tg-aravis");
  auto cam = fake_camera(dir);
  AravisSource source(config());
  const auto frames = collect(source, 10, 10s);
  ASSERT_EQ(frames.size(), 10U) << source.last_problem() << "\n" << cam->err();
  EXPECT_TRUE(source.connected());
  EXPECT_NE(source.device().find("TG0001"), std::string::npos) << source.device();
  for (size_t i = 0; i < frames.size(); ++i) {
    const auto& f = frames[i];
    EXPECT_GT(f.width_px, 0);
    EXPECT_EQ(f.data.size(), static_cast<size_t>(f.width_px * f.height_px) * (f.format == PixelFormat::kGray8 ? 1 : 3));
    EXPECT_LT(std::llabs(clock::now_ns() - f.exposure_start_ns), 2'000'000'000LL);
    if (i > 0) {
      EXPECT_GT(f.exposure_start_ns, frames[i - 1].exposure_start_ns);
    }
  }
  const auto c = source.counters();
  EXPECT_EQ(c.frames, 10);
  EXPECT_EQ(c.restarts, 0);
}

// arv-fake-gv-camera-0.8 drops GVSP packets when asked (-r) but does not answer PACKETRESEND
// commands (its GVCP handler has no case for them), so the resend path shows as requests sent and
// the frames they could not complete counted lost; complete frames still come through.
TEST(AravisFakeCamera, LostPacketsAreAskedForAgainAndIncompleteFramesCounted) {
  REQUIRE_FAKE_CAMERA();
  const std::string dir = test::temp_dir("tg-aravis-loss");
  auto cam = fake_camera(dir, 2);  // 0.2 % of GVSP packets dropped by the camera
  AravisSource with_resend(config());
  const auto frames = collect(with_resend, 5, 15s);
  EXPECT_EQ(frames.size(), 5U) << with_resend.last_problem();
  const auto end = std::chrono::steady_clock::now() + 10s;
  while ((with_resend.counters().resend_requests == 0 || with_resend.counters().lost == 0) && std::chrono::steady_clock::now() < end) {
    with_resend.next_frame(200);
  }
  const auto c = with_resend.counters();
  EXPECT_GT(c.resend_requests, 0) << "the stream asked for no missing packet";
  EXPECT_GT(c.lost, 0);
  EXPECT_GT(c.frames, 0);
}

TEST(AravisFakeCamera, WithoutResendLossMakesIncompleteFramesWhichAreCounted) {
  REQUIRE_FAKE_CAMERA();
  const std::string dir = test::temp_dir("tg-aravis-noresend");
  auto cam = fake_camera(dir, 2);
  auto cfg = config();
  cfg.packet_resend = false;
  AravisSource source(cfg);
  const auto end = std::chrono::steady_clock::now() + 5s;
  while (source.counters().lost == 0 && std::chrono::steady_clock::now() < end) source.next_frame(200);
  const auto c = source.counters();
  EXPECT_GT(c.lost, 0) << "packet loss without resend should leave incomplete frames";
  EXPECT_EQ(c.resend_requests, 0);
}

TEST(AravisFakeCamera, CameraThatVanishesIsReconnectedWhenItReturns) {
  REQUIRE_FAKE_CAMERA();
  const std::string dir = test::temp_dir("tg-aravis-vanish");
  auto cam = fake_camera(dir);
  AravisSource source(config());
  ASSERT_EQ(collect(source, 3, 10s).size(), 3U) << source.last_problem();
  cam->signal(SIGKILL);  // gone mid-stream, as a camera losing power
  cam->wait(2s);
  cam.reset();
  const auto end = std::chrono::steady_clock::now() + 5s;
  while (source.connected() && std::chrono::steady_clock::now() < end) source.next_frame(200);
  EXPECT_FALSE(source.connected()) << "the driver did not notice the camera was gone";
  cam = fake_camera(dir);
  const auto after = collect(source, 3, 15s);
  EXPECT_EQ(after.size(), 3U) << source.last_problem();
  EXPECT_EQ(source.counters().restarts, 1);
}

TEST(V4l2Camera, CapturesFromAVideoDevice) {
  bool any = false;
  if (DIR* d = opendir("/dev")) {
    while (dirent* e = readdir(d)) any = any || std::string(e->d_name).rfind("video", 0) == 0;
    closedir(d);
  }
  if (!any) GTEST_SKIP() << "no /dev/video* on this machine: the V4L2 capture path cannot run here "
                            "(conversions and time stamp mapping are unit-tested)";
  V4l2Source source(V4l2Config{});
  std::optional<CameraFrame> f;
  for (int i = 0; i < 30 && !f; ++i) f = source.next_frame(200);
  ASSERT_TRUE(f) << source.last_problem();
  EXPECT_LT(std::llabs(clock::now_ns() - f->exposure_start_ns), 2'000'000'000LL);
}

}  // namespace
}  // namespace tg::camera

namespace tg::camera {
namespace {

// tg-head with the aravis camera: JPEG images of the fake camera cross LCM as camera chunks, with
// the configured rate, the downscale and the calibration scaled with it.
TEST(HeadCamera, PublishesJpegChunksOfTheGigECamera) {
  REQUIRE_FAKE_CAMERA();
  const std::string dir = test::temp_dir("tg-head-camera");
  auto cam = fake_camera(dir);
  const std::string cfg = dir + "/head.yaml";
  std::ofstream(cfg) << "head_id: F1\n"
                        "scenario: " << test::source("deploy/config/demo/scenario.yaml") << "\n"
                        "lidar:\n"
                        "  driver: sim\n"
                        "  mount: {xyz_m: [1.0, 0.6, 4.5], rpy_deg: [0, -20, 0]}\n"
                        "camera:\n"
                        "  driver: aravis\n"
                        "  rate_hz: 5\n"
                        "  mount: {xyz_m: [1.0, 0.6, 4.4], rpy_deg: [-90, 0, -90]}\n"
                        "  intrinsics: {fx_px: 600, fy_px: 600, cx_px: 255.5, cy_px: 255.5, distortion: [0.1, 0, 0, 0, 0]}\n"
                        "  jpeg: {quality: 80, max_width_px: 256}\n"
                        "  aravis: {name: 127.0.0.1, frame_rate_hz: 20, socket_buffer: auto, packet_resend: true}\n";
  Bus bus{std::string(kDefaultLcmUrl)};
  std::mutex m;
  std::map<int64_t, std::vector<tg::camera_chunk>> images;
  std::vector<tg::device_status> status;
  bus.subscribe<tg::camera_chunk>("TG_CAMERA_F1", [&](const std::string&, const tg::camera_chunk& c, int64_t) {
    const std::lock_guard lock(m);
    images[c.frame_id].push_back(c);
  });
  bus.subscribe<tg::device_status>("TG_DEVICE_F1", [&](const std::string&, const tg::device_status& s, int64_t) {
    const std::lock_guard lock(m);
    if (s.kind == tg::device_status::KIND_CAMERA) status.push_back(s);
  });
  test::ChildProcess head({test::bin("tg-head"), "--config", cfg}, dir + "/head");
  const auto start = std::chrono::steady_clock::now();
  const bool enough = test::wait_until([&] {
    bus.handle(20);
    const std::lock_guard lock(m);
    // A lost frame while the stream starts makes one report DEGRADED; a steady stream reports OK.
    return images.size() >= 6 && !status.empty() && status.back().frames > 0 &&
           status.back().state == tg::device_status::STATE_OK;
  }, 20s);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_TRUE(enough) << head.err();
  const std::lock_guard lock(m);
  // Rate: 5 images/s out of a 20 fps camera (the first comes after the start-up).
  EXPECT_LE(static_cast<double>(images.size()), 5 * seconds + 2);
  const auto& first = images.begin()->second;
  ASSERT_EQ(static_cast<int>(first.size()), first[0].chunk_count);
  std::vector<uint8_t> jpeg;
  for (int i = 0; i < first[0].chunk_count; ++i)
    for (const auto& c : first)
      if (c.chunk_index == i) jpeg.insert(jpeg.end(), c.data.begin(), c.data.end());
  const auto img = decode_jpeg(jpeg);
  ASSERT_TRUE(img);
  EXPECT_EQ(img->width_px, first[0].width_px);
  EXPECT_LE(first[0].width_px, 256);
  const double factor = 600.0 / first[0].fx_px;  // the downscale
  EXPECT_NEAR(first[0].cx_px, (255.5 + 0.5) / factor - 0.5, 1e-9);
  EXPECT_DOUBLE_EQ(first[0].distortion[0], 0.1);
  EXPECT_LT(std::llabs(clock::now_ns() - first[0].exposure_start_ns), 30'000'000'000LL);
  EXPECT_EQ(status.back().driver, "aravis");
  EXPECT_EQ(status.back().detail, "");
}

}  // namespace
}  // namespace tg::camera
