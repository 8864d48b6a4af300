// tg_fuzz_seeds <out dir> [shared data dir]: writes a seed corpus per fuzz target, from the real
// captures where they exist (Ouster metadata and packets, pcap files) and from the encoders of this
// project (Livox, candump, PTP, LCM, JPEG). Seeds are made at test time, never committed.
#include <tg/camera_chunk.hpp>
#include <tg/heartbeat.hpp>
#include <tg/lidar_chunk.hpp>
#include <tg/odometry.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "firmware/camera/image.hpp"
#include "firmware/can/candump.hpp"
#include "firmware/lidar/livox/point_packet.hpp"
#include "firmware/lidar/livox/protocol.hpp"
#include "firmware/lidar/pcap/pcap_reader.hpp"
#include "firmware/time/ptp_management.hpp"

namespace fs = std::filesystem;

namespace {

int written = 0;

void put(const fs::path& dir, const std::string& name, const std::vector<uint8_t>& bytes) {
  fs::create_directories(dir);
  std::ofstream(dir / name, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  ++written;
}

std::vector<uint8_t> file(const fs::path& p, size_t max = SIZE_MAX) {
  std::ifstream in(p, std::ios::binary);
  std::vector<uint8_t> b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (b.size() > max) b.resize(max);
  return b;
}

template <class Msg>
std::vector<uint8_t> lcm_bytes(uint8_t which, const Msg& m) {
  std::vector<uint8_t> b(static_cast<size_t>(m.getEncodedSize()) + 1);
  b[0] = which;
  m.encode(b.data() + 1, 0, m.getEncodedSize());
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: tg_fuzz_seeds <out dir> [shared data dir]\n");
    return 2;
  }
  const fs::path out = argv[1];
  const fs::path real = argc > 2 ? fs::path(argv[2]) / "real/ouster_sdk_pcaps" : fs::path();

  // Ouster: metadata documents (mode 0) and packets for the target's sensors (modes 1-3).
  if (!real.empty() && fs::exists(real)) {
    for (const auto& e : fs::directory_iterator(real)) {
      if (e.path().extension() == ".json") {
        auto b = file(e.path());
        b.insert(b.begin(), 0);
        put(out / "ouster", e.path().filename().string(), b);
      }
    }
    struct Capture { const char* name; uint8_t mode; size_t bytes; };
    for (const Capture c : {Capture{"OS-1-32-G_v2.1.1_1024x10.pcap", 1, 6464}, Capture{"OS-1-128_v2.3.0_1024x10_lb_n3.pcap", 2, 8448},
                            Capture{"OS-2-128-U1_v2.3.0_1024x10.pcap", 3, 24832}}) {
      if (!fs::exists(real / c.name)) continue;
      auto reader = tg::pcap::PcapReader::open((real / c.name).string());
      std::vector<uint8_t> seed{c.mode};
      int n = 0;
      while (auto d = reader.next()) {
        if (d->payload.size() != c.bytes) continue;
        seed.push_back(static_cast<uint8_t>(d->payload.size()));
        seed.push_back(static_cast<uint8_t>(d->payload.size() >> 8));
        seed.insert(seed.end(), d->payload.begin(), d->payload.end());
        if (++n % 2 == 0) {
          put(out / "ouster", std::string(c.name) + "." + std::to_string(n), seed);
          seed = {c.mode};
        }
        if (n >= 8) break;
      }
    }
    // pcap: the one-packet capture whole, and the heads of the others.
    for (const auto& e : fs::directory_iterator(real))
      if (e.path().extension() == ".pcap") put(out / "pcap", e.path().filename().string(), file(e.path(), 40000));
  }

  // Livox: control frames and point packets of each data type.
  using namespace tg::lidar::livox;
  put(out / "livox", "broadcast", encode({CmdType::kMessage, 1, kSetGeneral, kCmdBroadcast, encode_broadcast({"0TFDG3U99101431", DeviceType::kHorizon})}));
  put(out / "livox", "handshake", encode({CmdType::kCommand, 2, kSetGeneral, kCmdHandshake, encode_handshake({0x7f000001, 56001, 56000, 56002})}));
  put(out / "livox", "extrinsic", encode({CmdType::kAck, 3, kSetLidar, kCmdReadExtrinsic, encode_extrinsic_ack({1, 2, 3, 4, 5, 6})}));
  for (DataType t : {DataType::kCartesian, DataType::kExtCartesian, DataType::kDualExtCartesian, DataType::kTripleExtCartesian}) {
    PointPacketHeader h;
    h.version = kPointPacketVersion;
    h.data_type = t;
    std::vector<uint8_t> seed;
    for (int p = 0; p < 3; ++p) {
      set_timestamp_ns(h, 1'000'000'000 + p * 400'000);
      std::vector<RawPoint> pts(static_cast<size_t>(groups_per_packet(t) * returns_per_group(t)));
      for (size_t i = 0; i < pts.size(); ++i) {
        pts[i].x_m = 5.0f + static_cast<float>(i) * 0.01f;
        pts[i].tag = static_cast<uint8_t>(i % 7);
      }
      const auto packet = encode_point_packet(h, pts);
      seed.push_back(0);
      seed.push_back(static_cast<uint8_t>(packet.size()));
      seed.push_back(static_cast<uint8_t>(packet.size() >> 8));
      seed.insert(seed.end(), packet.begin(), packet.end());
    }
    put(out / "livox", "points-" + std::to_string(static_cast<int>(t)), seed);
  }

  // candump: a short drive with every frame kind.
  {
    std::string log;
    for (int i = 0; i < 20; ++i) {
      tg::can::CanFrame f;
      f.id = 0x181;
      f.len = 8;
      f.data[0] = static_cast<uint8_t>(i * 10);
      f.data[4] = 0x88;
      f.data[5] = 0x13;
      f.data[6] = 1;
      f.timestamp_ns = 1'700'000'000'000'000'000 + i * 20'000'000LL;
      log += tg::can::format_candump_line(f, "can0") + "\n";
    }
    log += "(1700000001.000000) can0 20000040#0000000000000000\n(1700000001.100000) can0 12345678#R\n(1700000001.2) can0 123##1AABB\n";
    put(out / "candump", "drive.log", std::vector<uint8_t>(log.begin(), log.end()));
  }

  // PTP responses.
  {
    std::vector<uint8_t> port(26, 0);
    port[10] = 9;
    put(out / "ptp", "port_data_set", tg::timing::encode_response(tg::timing::kMgmtPortDataSet, 1, port));
    std::vector<uint8_t> status(50, 0);
    status[7] = 0x10;
    status[41] = 1;
    put(out / "ptp", "time_status_np", tg::timing::encode_response(tg::timing::kMgmtTimeStatusNp, 2, status));
  }

  // LCM messages, one per type (first byte: the type the target decodes).
  {
    tg::lidar_chunk c{};
    c.head_id = "F1";
    c.chunk_count = 1;
    c.npoints = 3;
    c.x_mm = c.y_mm = c.z_mm = c.time_offset_ns = {1, 2, 3};
    c.reflectivity = c.tag = {4, 5, 6};
    put(out / "lcm", "lidar_chunk", lcm_bytes(0, c));
    tg::camera_chunk k{};
    k.head_id = "F1";
    k.nbytes = 4;
    k.data = {0xFF, 0xD8, 0xFF, 0xD9};
    put(out / "lcm", "camera_chunk", lcm_bytes(1, k));
    tg::odometry o{};
    o.source = "candump";
    put(out / "lcm", "odometry", lcm_bytes(2, o));
    tg::heartbeat hb{};
    hb.process = "tg-head";
    put(out / "lcm", "heartbeat", lcm_bytes(4, hb));
  }

  // JPEG.
  {
    tg::camera::Image img{32, 24, 3, std::vector<uint8_t>(32 * 24 * 3)};
    for (size_t i = 0; i < img.pixels.size(); ++i) img.pixels[i] = static_cast<uint8_t>(i * 7);
    put(out / "jpeg", "rgb.jpg", tg::camera::encode_jpeg(img, 75));
    img.channels = 1;
    img.pixels.resize(32 * 24);
    put(out / "jpeg", "gray.jpg", tg::camera::encode_jpeg(img, 50));
  }
  std::printf("wrote %d seeds under %s\n", written, out.c_str());
  return 0;
}
