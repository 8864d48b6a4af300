// Head-side costs (issue 6 item 10): LiDAR decode + frame assembly + chunking + LCM encoding + a UDP
// send per chunk, per point, for the real Ouster capture and for Livox packets; JPEG encoding of a
// 5 MP frame, whole and downscaled. Counters give the fraction of one core at the target rates:
// core_at_240k_pts (240,000 points/s per head) and core_at_10fps (camera frames at 10 fps).
//   tg_bench_drivers [--benchmark_filter=...]     (TG_SHARED_DATA for the real capture)
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <random>

#include "firmware/camera/camera_chunker.hpp"
#include "firmware/head/lidar_chunker.hpp"
#include "firmware/lidar/livox/livox_decoder.hpp"
#include "firmware/lidar/ouster/frame_assembler.hpp"
#include "firmware/lidar/pcap/pcap_reader.hpp"

namespace {

std::string shared(const std::string& rel) {
  const char* env = std::getenv("TG_SHARED_DATA");
  return std::string(env && *env ? env : TG_SHARED_DATA) + "/" + rel;
}

// The publish step without a bus: every chunk encoded as LCM would, then sent as one datagram to
// a closed loopback port (the kernel's send path is the cost, the datagram is dropped).
struct Sender {
  int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in to{};
  std::vector<uint8_t> buf;
  Sender() {
    to.sin_family = AF_INET;
    to.sin_port = htons(9);  // discard
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  }
  ~Sender() { ::close(fd); }
  template <class Msg>
  void send(const Msg& m) {
    buf.resize(static_cast<size_t>(m.getEncodedSize()));
    m.encode(buf.data(), 0, static_cast<int>(buf.size()));
    ::sendto(fd, buf.data(), buf.size(), 0, reinterpret_cast<sockaddr*>(&to), sizeof to);
  }
};

void BM_OusterDecodeAssemblePublish(benchmark::State& state) {
  const std::string pcap = shared("real/ouster_sdk_pcaps/OS-1-128_v2.3.0_1024x10_lb_n3.pcap");
  std::vector<std::vector<uint8_t>> packets;
  tg::lidar::ouster::Metadata meta;
  try {
    meta = tg::lidar::ouster::load_metadata(shared("real/ouster_sdk_pcaps/OS-1-128_v2.3.0_1024x10.json"));
    auto reader = tg::pcap::PcapReader::open(pcap);
    while (auto d = reader.next())
      if (d->dst_port == 7502) packets.push_back(std::move(d->payload));
  } catch (const std::exception& e) {
    state.SkipWithError(("real capture not found: " + std::string(e.what())).c_str());
    return;
  }
  Sender sender;
  tg::head::FrameIdentity id{"F1", 1, 0, Eigen::Isometry3d::Identity()};
  int64_t points = 0;
  for (auto _ : state) {
    tg::lidar::ouster::FrameAssembler assembler(meta);
    std::vector<tg::lidar::ouster::SensorFrame> frames;
    for (const auto& p : packets) assembler.add(p, frames);
    for (const auto& f : frames) {
      for (const auto& c : tg::head::chunk_frame(f.frame, id)) sender.send(c);
      points += static_cast<int64_t>(f.frame.points.size());
    }
  }
  state.counters["points"] = benchmark::Counter(static_cast<double>(points), benchmark::Counter::kIsRate);
  state.counters["core_at_240k_pts"] = benchmark::Counter(static_cast<double>(points) / 240000.0,
                                                          benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
// Rates are per CPU second of the process (MeasureProcessCPUTime without UseRealTime): what a head's
// core is asked for, whatever else the machine runs.
BENCHMARK(BM_OusterDecodeAssemblePublish)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

void BM_LivoxDecodeAssemblePublish(benchmark::State& state) {
  using namespace tg::lidar::livox;
  // One second of a Horizon: 2500 extended-Cartesian packets of 96 points, every 50th tagged noise.
  std::vector<std::vector<uint8_t>> packets;
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(-20, 20);
  for (int i = 0; i < 2500; ++i) {
    PointPacketHeader h;
    h.version = kPointPacketVersion;
    h.data_type = DataType::kExtCartesian;
    set_timestamp_ns(h, 1'000'000'000 + static_cast<int64_t>(i) * 400'000);
    std::vector<RawPoint> pts(96);
    for (size_t k = 0; k < pts.size(); ++k) {
      pts[k] = {u(rng), u(rng), u(rng), static_cast<uint8_t>(k), static_cast<uint8_t>(k % 50 == 0 ? 1 : 0), 0, 0};
    }
    packets.push_back(encode_point_packet(h, pts));
  }
  Sender sender;
  tg::head::FrameIdentity id{"F1", 1, 0, Eigen::Isometry3d::Identity()};
  int64_t points = 0;
  for (auto _ : state) {
    LivoxDecoder decoder;
    std::vector<tg::lidar::LidarFrame> frames;
    int64_t arrival = 1'700'000'000'000'000'000;
    for (const auto& p : packets) {
      decoder.add(56001, p, arrival, frames);
      arrival += 400'000;
    }
    decoder.flush(frames);
    for (const auto& f : frames) {
      for (const auto& c : tg::head::chunk_frame(f, id)) sender.send(c);
      points += static_cast<int64_t>(f.points.size());
    }
  }
  state.counters["points"] = benchmark::Counter(static_cast<double>(points), benchmark::Counter::kIsRate);
  state.counters["core_at_240k_pts"] = benchmark::Counter(static_cast<double>(points) / 240000.0,
                                                          benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_LivoxDecodeAssemblePublish)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

// 5 MP (2448 x 2048), as a GigE camera delivers it: Mono8 or Bayer RG8 (converted to RGB on the
// head). Arguments: format (0 Mono8, 1 BayerRG8), max_width_px (2448: no downscale).
void BM_Jpeg5MP(benchmark::State& state) {
  tg::camera::CameraFrame f;
  f.width_px = 2448;
  f.height_px = 2048;
  f.format = state.range(0) == 0 ? tg::camera::PixelFormat::kGray8 : tg::camera::PixelFormat::kBayerRg8;
  f.data.resize(static_cast<size_t>(f.width_px) * static_cast<size_t>(f.height_px));
  // A tunnel-like image: smooth shading with texture, not noise (noise is JPEG's worst case).
  std::mt19937 rng(2);
  for (int y = 0; y < f.height_px; ++y)
    for (int x = 0; x < f.width_px; ++x)
      f.data[static_cast<size_t>(y) * static_cast<size_t>(f.width_px) + static_cast<size_t>(x)] =
          static_cast<uint8_t>(60 + 40 * std::sin(x * 0.01) + 30 * std::cos(y * 0.013) + (rng() % 12));
  const tg::camera::EncoderConfig cfg{85, static_cast<int>(state.range(1))};
  size_t bytes = 0;
  int64_t frames = 0;
  for (auto _ : state) {
    auto img = tg::camera::encode_frame(f, cfg);
    benchmark::DoNotOptimize(img);
    bytes = img->jpeg.size();
    ++frames;
  }
  state.counters["jpeg_kB"] = static_cast<double>(bytes) / 1000.0;
  state.counters["core_at_10fps"] = benchmark::Counter(static_cast<double>(frames) / 10.0,
                                                       benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_Jpeg5MP)->Args({0, 2448})->Args({0, 1280})->Args({1, 2448})->Args({1, 1280})
    ->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

}  // namespace

BENCHMARK_MAIN();
