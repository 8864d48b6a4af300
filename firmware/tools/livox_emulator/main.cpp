// tg-livox-emu: a Livox Horizon on UDP, from the published SDK v1 protocol, for testing the livox
// driver without the device. It broadcasts its broadcast code, answers handshake, device info,
// extrinsic read-back, return mode, IMU rate, sampling start/stop, heartbeat and disconnect, and
// while sampling streams point packets (extended Cartesian, or dual when asked) of a simulated
// tunnel at the Horizon's 240,000 firings/s, plus 200 Hz IMU packets. Like the device it stops
// streaming and goes back to broadcasting when heartbeats stop for 3 s. Faults for tests: drop or
// swap every Nth data packet, tag every Nth point as noise, and SIGUSR1 = a device restart (silent
// for --restart-ms, clock from zero again, handshake forgotten).
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <atomic>
#include <cmath>
#include <csignal>
#include <cstring>
#include <algorithm>
#include <random>
#include <thread>

#include "common/clock.hpp"
#include "common/process.hpp"
#include "firmware/lidar/livox/point_packet.hpp"
#include "firmware/lidar/livox/protocol.hpp"

namespace {

using namespace tg;
using namespace tg::lidar::livox;

std::atomic<bool> g_restart{false};
void on_usr1(int) { g_restart = true; }

struct Options {
  std::string code = "0TFDG3U99101431";
  std::string address = "127.0.0.2";         // the device's own address (any 127.x works on loopback)
  std::string broadcast_to = "127.0.0.1";
  uint16_t broadcast_port = kBroadcastPort;
  uint16_t cmd_port = kDeviceCommandPort;
  int timestamp_type = 0;
  double firing_rate_hz = 240'000;
  int drop_every = 0, swap_every = 0, noise_every = 50;
  int restart_ms = 1500;
  float extrinsic[6] = {0, 0, 0, 0, 0, 0};
};

int open_socket(const std::string& address, uint16_t port) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  const int one = 1;
  setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  setsockopt(fd, SOL_SOCKET, SO_BROADCAST, &one, sizeof one);
  sockaddr_in sa{};
  sa.sin_family = AF_INET;
  sa.sin_port = htons(port);
  inet_pton(AF_INET, address.c_str(), &sa.sin_addr);
  if (::bind(fd, reinterpret_cast<sockaddr*>(&sa), sizeof sa) != 0) {
    throw std::runtime_error("cannot bind " + address + ":" + std::to_string(port) + ": " + std::strerror(errno));
  }
  return fd;
}

void send_to(int fd, uint32_t ip, uint16_t port, const std::vector<uint8_t>& bytes) {
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(port);
  to.sin_addr.s_addr = htonl(ip);
  ::sendto(fd, bytes.data(), bytes.size(), 0, reinterpret_cast<sockaddr*>(&to), sizeof to);
}

// A tunnel of 4.5 m radius around the x axis, seen by a rosette-like scan over 81.7 x 25.1 deg.
RawPoint tunnel_point(int64_t firing, std::mt19937& rng) {
  const double t = static_cast<double>(firing);
  const double az = 0.5 * 81.7 * std::sin(t * 0.000731) * M_PI / 180.0;
  const double el = 0.5 * 25.1 * std::sin(t * 0.01903 + 0.3) * M_PI / 180.0;
  const double dx = std::cos(el) * std::cos(az), dy = std::cos(el) * std::sin(az), dz = std::sin(el);
  const double radial = std::hypot(dy, dz + 0.3);
  double r = radial > 1e-6 ? 4.5 / radial : 90.0;
  r = std::min(r, 90.0) + std::normal_distribution<double>(0, 0.01)(rng);
  RawPoint p;
  p.x_m = static_cast<float>(r * dx);
  p.y_m = static_cast<float>(r * dy);
  p.z_m = static_cast<float>(r * dz);
  p.reflectivity = static_cast<uint8_t>(40 + (firing % 60));
  return p;
}

int run(int argc, char** argv) {
  CLI::App app{"tg-livox-emu: Livox Horizon emulator (SDK v1 protocol) for tests"};
  Options o;
  std::vector<float> ext;
  app.add_option("--broadcast-code", o.code, "device broadcast code");
  app.add_option("--address", o.address, "device IPv4 address to bind (loopback: 127.0.0.2)");
  app.add_option("--broadcast-to", o.broadcast_to, "where broadcasts go (a host address on loopback)");
  app.add_option("--broadcast-port", o.broadcast_port, "broadcast destination port");
  app.add_option("--cmd-port", o.cmd_port, "device command port");
  app.add_option("--timestamp-type", o.timestamp_type, "0 none, 1 PTP, 3 PPS+GPS, 4 PPS")->check(CLI::IsMember({0, 1, 3, 4}));
  app.add_option("--firing-rate-hz", o.firing_rate_hz, "firings per second");
  app.add_option("--drop-every", o.drop_every, "drop every Nth data packet (0: none)");
  app.add_option("--swap-every", o.swap_every, "send every Nth data packet after the next one (0: none)");
  app.add_option("--noise-every", o.noise_every, "tag every Nth point as high-confidence noise (0: none)");
  app.add_option("--restart-ms", o.restart_ms, "silence of a restart (SIGUSR1)");
  app.add_option("--extrinsic", ext, "roll pitch yaw (deg) x y z (mm) reported by extrinsic read-back")->expected(6);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? process::kExitOk : process::kExitConfig;
  }
  for (size_t i = 0; i < ext.size() && i < 6; ++i) o.extrinsic[i] = ext[i];
  std::signal(SIGUSR1, on_usr1);

  const int cmd_fd = open_socket(o.address, o.cmd_port);
  const int data_fd = open_socket(o.address, 0);
  in_addr bcast{};
  inet_pton(AF_INET, o.broadcast_to.c_str(), &bcast);
  const uint32_t broadcast_ip = ntohl(bcast.s_addr);

  std::mt19937 rng(7);
  uint32_t host_ip = 0;
  uint16_t host_data = 0, host_cmd = 0, host_imu = 0;
  bool sampling = false;
  ReturnMode return_mode = ReturnMode::kFirst;
  bool imu_on = false;
  int64_t boot_ns = clock::monotonic_ns();
  int64_t last_heartbeat = 0, last_broadcast = 0, last_imu = 0, next_firing_time = 0;
  int64_t firing = 0, data_packets = 0;
  std::vector<uint8_t> held;  // a packet delayed for --swap-every
  uint16_t seq = 0;
  spdlog::info("livox emulator {} on {}:{}", o.code, o.address, o.cmd_port);

  while (!process::stop_requested()) {
    if (g_restart.exchange(false)) {
      spdlog::info("restart: silent for {} ms", o.restart_ms);
      sampling = false;
      host_ip = 0;
      held.clear();
      process::sleep_ms(o.restart_ms);
      // Drain whatever the host sent while we were "off".
      uint8_t junk[2048];
      while (::recv(cmd_fd, junk, sizeof junk, MSG_DONTWAIT) > 0) {}
      boot_ns = clock::monotonic_ns();
      firing = 0;
    }
    const int64_t now = clock::monotonic_ns();
    if (host_ip == 0 && now - last_broadcast > 1000 * clock::kNsPerMs) {
      send_to(cmd_fd, broadcast_ip, o.broadcast_port,
              encode({CmdType::kMessage, seq++, kSetGeneral, kCmdBroadcast, encode_broadcast({o.code, DeviceType::kHorizon})}));
      last_broadcast = now;
    }
    if (host_ip != 0 && now - last_heartbeat > 3000 * clock::kNsPerMs) {
      spdlog::info("no heartbeat for 3 s: back to broadcasting");
      host_ip = 0;
      sampling = false;
    }
    pollfd p{cmd_fd, POLLIN, 0};
    if (::poll(&p, 1, sampling ? 1 : 20) > 0) {
      uint8_t buf[2048];
      sockaddr_in from{};
      socklen_t len = sizeof from;
      const ssize_t n = ::recvfrom(cmd_fd, buf, sizeof buf, 0, reinterpret_cast<sockaddr*>(&from), &len);
      ControlFrame f;
      if (n > 0 && decode(std::span<const uint8_t>(buf, static_cast<size_t>(n)), f) == FrameError::kNone &&
          f.type == CmdType::kCommand) {
        const uint32_t from_ip = ntohl(from.sin_addr.s_addr);
        const uint16_t from_port = ntohs(from.sin_port);
        std::vector<uint8_t> ack{0};
        bool answer = true;
        if (f.cmd_set == kSetGeneral && f.cmd_id == kCmdHandshake) {
          if (auto h = parse_handshake(f.payload)) {
            host_ip = h->host_ipv4;
            host_data = h->data_port;
            host_cmd = h->cmd_port;
            host_imu = h->imu_port;
            last_heartbeat = now;
            spdlog::info("handshake: data to port {}, imu to port {}", host_data, host_imu);
          } else {
            ack = {1};
          }
        } else if (host_ip == 0 || from_ip != host_ip) {
          answer = false;  // not connected to this host: ignore, as the device does
        } else if (f.cmd_set == kSetGeneral && f.cmd_id == kCmdHeartbeat) {
          last_heartbeat = now;
          ack = encode_heartbeat_ack({0, static_cast<uint8_t>(sampling ? 1 : 0), 0, 0});
        } else if (f.cmd_set == kSetGeneral && f.cmd_id == kCmdDeviceInfo) {
          ack = {0, 6, 1, 0, 3};  // firmware 06.01.00.03
        } else if (f.cmd_set == kSetGeneral && f.cmd_id == kCmdSampling && !f.payload.empty()) {
          sampling = f.payload[0] == 1;
          next_firing_time = now;
          spdlog::info("sampling {}", sampling ? "started" : "stopped");
        } else if (f.cmd_set == kSetGeneral && f.cmd_id == kCmdDisconnect) {
          sampling = false;
          host_ip = 0;
        } else if (f.cmd_set == kSetLidar && f.cmd_id == kCmdReadExtrinsic) {
          ack = encode_extrinsic_ack({o.extrinsic[0], o.extrinsic[1], o.extrinsic[2], static_cast<int32_t>(o.extrinsic[3]),
                                      static_cast<int32_t>(o.extrinsic[4]), static_cast<int32_t>(o.extrinsic[5])});
        } else if (f.cmd_set == kSetLidar && f.cmd_id == kCmdSetReturnMode && !f.payload.empty() && f.payload[0] <= 2) {
          return_mode = static_cast<ReturnMode>(f.payload[0]);
        } else if (f.cmd_set == kSetLidar && f.cmd_id == kCmdSetImuRate && !f.payload.empty()) {
          imu_on = f.payload[0] == 1;
        } else {
          ack = {3};  // not supported
        }
        if (answer) send_to(cmd_fd, from_ip, from_port, encode({CmdType::kAck, f.seq, f.cmd_set, f.cmd_id, ack}));
        (void)host_cmd;
      }
    }
    if (!sampling || host_ip == 0) continue;
    // Stream what the firing clock has produced since the last pass.
    const DataType type = return_mode == ReturnMode::kDual ? DataType::kDualExtCartesian : DataType::kExtCartesian;
    const int groups = groups_per_packet(type);
    const int64_t packet_ns = static_cast<int64_t>(groups * 1e9 / o.firing_rate_hz);
    while (next_firing_time + packet_ns <= clock::monotonic_ns()) {
      PointPacketHeader h;
      h.version = kPointPacketVersion;
      h.timestamp_type = static_cast<TimestampType>(o.timestamp_type);
      h.data_type = type;
      const int64_t device_ns = next_firing_time - boot_ns;
      const int64_t real_ns = clock::now_ns() - (clock::monotonic_ns() - next_firing_time);
      switch (h.timestamp_type) {
        case TimestampType::kPtp: set_timestamp_ns(h, real_ns + 37'000'000'000); break;
        case TimestampType::kPpsGps: set_timestamp_utc(h, real_ns); break;
        case TimestampType::kPps: set_timestamp_ns(h, (device_ns / 1'000'000'000) * 1'000'000'000 + real_ns % 1'000'000'000); break;
        default: set_timestamp_ns(h, device_ns); break;
      }
      std::vector<RawPoint> pts;
      for (int g = 0; g < groups; ++g, ++firing) {
        RawPoint pt = tunnel_point(firing, rng);
        if (o.noise_every > 0 && firing % o.noise_every == 0) pt.tag = 0x01;
        pts.push_back(pt);
        if (type == DataType::kDualExtCartesian) {
          RawPoint second = pt;
          second.x_m *= 1.02f; second.y_m *= 1.02f; second.z_m *= 1.02f;
          second.tag = static_cast<uint8_t>(second.tag | 0x10);
          pts.push_back(second);
        }
      }
      next_firing_time += packet_ns;
      ++data_packets;
      const auto bytes = encode_point_packet(h, pts);
      if (o.drop_every > 0 && data_packets % o.drop_every == 0) continue;
      if (o.swap_every > 0 && data_packets % o.swap_every == 0) {
        held = bytes;
        continue;
      }
      send_to(data_fd, host_ip, host_data, bytes);
      if (!held.empty()) {
        send_to(data_fd, host_ip, host_data, held);
        held.clear();
      }
    }
    if (imu_on && host_imu != 0 && clock::monotonic_ns() - last_imu >= 5 * clock::kNsPerMs) {
      last_imu = clock::monotonic_ns();
      PointPacketHeader h;
      h.version = kPointPacketVersion;
      h.timestamp_type = static_cast<TimestampType>(o.timestamp_type);
      h.data_type = DataType::kImu;
      set_timestamp_ns(h, last_imu - boot_ns);
      ImuSample s;
      s.accel_g[2] = 1.0f;
      send_to(data_fd, host_ip, host_imu, encode_imu_packet(h, s));
    }
  }
  ::close(cmd_fd);
  ::close(data_fd);
  return process::kExitOk;
}

}  // namespace

int main(int argc, char** argv) { return tg::process::run("tg-livox-emu", argc, argv, run); }
