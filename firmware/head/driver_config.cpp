#include "firmware/head/driver_config.hpp"

#include <algorithm>
#include <filesystem>

#include "common/config.hpp"
#include "common/pose.hpp"

namespace tg::head {
namespace {

std::string resolve(const std::string& path, const std::string& dir) {
  if (path.empty() || path.front() == '/') return path;
  return (std::filesystem::path(dir) / path).lexically_normal().string();
}

}  // namespace

void parse_lidar_driver(config::Node& lidar, const std::string& driver, LidarDriverConfigs& out) {
  if (driver == "ouster") {
    auto n = lidar.map("ouster");
    auto& c = out.ouster;
    c.metadata = n.text("metadata");
    c.bind_address = n.text("bind_address", c.bind_address);
    c.udp_port = static_cast<int>(n.integer("udp_port", {0, 65535}, 0));
    c.receive_buffer_bytes = static_cast<int>(n.integer("receive_buffer_bytes", {65536, 256 << 20, "B"}, c.receive_buffer_bytes));
    c.clock = n.choice("clock", {"auto", "ptp", "free"}, c.clock);
    c.silence_ms = static_cast<int>(n.integer("silence_ms", {20, 10000, "ms"}, c.silence_ms));
    n.finish();
  } else if (driver == "livox") {
    auto n = lidar.map("livox");
    auto& c = out.livox;
    c.broadcast_code = n.text("broadcast_code", c.broadcast_code);
    if (c.broadcast_code.size() > 15) throw config::Error(n.key_path("broadcast_code"), c.broadcast_code, "at most 15 characters");
    c.device_ip = n.text("device_ip", c.device_ip);
    c.host_ip = n.text("host_ip", c.host_ip);
    c.bind_address = n.text("bind_address", c.bind_address);
    if (auto ports = n.optional_map("ports")) {
      c.broadcast_port = static_cast<int>(ports->integer("broadcast", {0, 65535}, c.broadcast_port));
      c.device_command_port = static_cast<int>(ports->integer("device_command", {1, 65535}, c.device_command_port));
      c.command_port = static_cast<int>(ports->integer("command", {0, 65535}, c.command_port));
      c.data_port = static_cast<int>(ports->integer("data", {0, 65535}, c.data_port));
      c.imu_port = static_cast<int>(ports->integer("imu", {0, 65535}, c.imu_port));
      ports->finish();
    }
    c.return_mode = n.choice("return_mode", {"first", "strongest", "dual"}, c.return_mode);
    c.imu_rate_hz = static_cast<int>(n.integer("imu_rate_hz", {0, 200, "Hz"}, c.imu_rate_hz));
    if (c.imu_rate_hz != 0 && c.imu_rate_hz != 200) {
      throw config::Error(n.key_path("imu_rate_hz"), std::to_string(c.imu_rate_hz), "0 or 200 (the rates a Livox IMU has)");
    }
    c.timestamp = n.choice("timestamp", {"auto", "none", "ptp", "pps_gps", "pps"}, c.timestamp);
    c.drop_noise = n.choice("drop_noise", {"high", "moderate", "none"}, c.drop_noise);
    c.frame_period_ms = static_cast<int>(n.integer("frame_period_ms", {10, 1000, "ms"}, c.frame_period_ms));
    c.firing_rate_hz = n.number("firing_rate_hz", {1000, 2'000'000, "Hz"}, c.firing_rate_hz);
    c.heartbeat_ms = static_cast<int>(n.integer("heartbeat_ms", {100, 2000, "ms"}, c.heartbeat_ms));
    c.lost_after_ms = static_cast<int>(n.integer("lost_after_ms", {200, 60000, "ms"}, c.lost_after_ms));
    c.receive_buffer_bytes = static_cast<int>(n.integer("receive_buffer_bytes", {65536, 256 << 20, "B"}, c.receive_buffer_bytes));
    if (auto e = n.optional_map("extrinsic")) {
      c.check_extrinsic = true;
      const auto rpy = e->numbers("rpy_deg", 3, {-360, 360, "deg"});
      const auto xyz = e->numbers("xyz_mm", 3, {-1e6, 1e6, "mm"});
      for (int i = 0; i < 3; ++i) {
        c.extrinsic_rpy_deg[i] = rpy[static_cast<size_t>(i)];
        c.extrinsic_xyz_mm[i] = xyz[static_cast<size_t>(i)];
      }
      e->finish();
    }
    n.finish();
  } else if (driver == "pcap") {
    auto n = lidar.map("pcap");
    auto& c = out.pcap;
    c.file = n.text("file");
    c.decoder = n.choice("decoder", {"ouster", "livox"}, c.decoder);
    c.metadata = n.text("metadata", std::string());
    if (c.decoder == "ouster" && c.metadata.empty()) {
      throw config::Error(n.key_path("metadata"), "<missing>", "the Ouster metadata JSON of the capture (decoder is ouster)");
    }
    c.udp_port = static_cast<int>(n.integer("udp_port", {0, 65535}, 0));
    c.pace = n.choice("pace", {"recorded", "fast"}, c.pace);
    c.speed = n.number("speed", {0.01, 100, "x"}, c.speed);
    c.timestamps = n.choice("timestamps", {"recorded", "now"}, c.timestamps);
    c.at_end = n.choice("at_end", {"idle", "loop", "exit"}, c.at_end);
    c.clock = n.choice("clock", {"auto", "ptp", "free"}, c.clock);
    n.finish();
  }
}

void parse_camera(config::Node& n, CameraConfig& c) {
  c.driver = n.choice("driver", {"none", "sim", "aravis", "v4l2"}, c.driver);
  c.rate_hz = n.number("rate_hz", {0.1, 120, "Hz"}, c.rate_hz);
  if (auto mount = n.optional_map("mount")) {
    const auto xyz = mount->numbers("xyz_m", 3, {-50, 50, "m"});
    const auto rpy = mount->numbers("rpy_deg", 3, {-360, 360, "deg"});
    mount->finish();
    c.vehicle_from_camera = pose::from_xyz_rpy({xyz[0], xyz[1], xyz[2]}, {rpy[0], rpy[1], rpy[2]});
  }
  if (auto in = n.optional_map("intrinsics")) {
    c.intrinsics.fx_px = in->number("fx_px", {1, 1e5, "px"});
    c.intrinsics.fy_px = in->number("fy_px", {1, 1e5, "px"});
    c.intrinsics.cx_px = in->number("cx_px", {0, 1e5, "px"});
    c.intrinsics.cy_px = in->number("cy_px", {0, 1e5, "px"});
    const auto d = in->numbers("distortion", 5, {-100, 100}, std::vector<double>(5, 0.0));
    for (size_t i = 0; i < 5; ++i) c.intrinsics.distortion[i] = d[i];
    in->finish();
  }
  if (auto j = n.optional_map("jpeg")) {
    c.jpeg.quality = static_cast<int>(j->integer("quality", {1, 100}, c.jpeg.quality));
    c.jpeg.max_width_px = static_cast<int>(j->integer("max_width_px", {64, 16384, "px"}, c.jpeg.max_width_px));
    j->finish();
  }
  if (c.driver == "sim") {
    if (auto s = n.optional_map("sim")) c.sim = sim::parse_sim_camera_config(*s);
    const auto r = c.sim.resolved();
    c.intrinsics = {r.fx_px, r.fy_px, r.cx_px, r.cy_px, r.distortion};
  } else if (c.driver == "aravis") {
    auto a = n.map("aravis");
    auto& g = c.aravis;
    g.name = a.text("name", g.name);
    g.serial = a.text("serial", g.serial);
    g.pixel_format = a.text("pixel_format", g.pixel_format);
    g.exposure_us = a.number("exposure_us", {0, 1e7, "us"}, g.exposure_us);
    g.frame_rate_hz = a.number("frame_rate_hz", {0, 1000, "Hz"}, g.frame_rate_hz);
    g.packet_size_bytes = static_cast<int>(a.integer("packet_size_bytes", {0, 16384, "B"}, g.packet_size_bytes));
    const std::string buffer = a.text("socket_buffer", std::string("auto"));
    if (buffer == "auto") {
      g.socket_buffer_auto = true;
    } else {
      try {
        g.socket_buffer_bytes = std::stoi(buffer);
        g.socket_buffer_auto = false;
      } catch (const std::exception&) {
        throw config::Error(a.key_path("socket_buffer"), buffer, "auto, or a size in bytes");
      }
    }
    g.packet_resend = a.boolean("packet_resend", g.packet_resend);
    g.packet_socket = a.boolean("packet_socket", g.packet_socket);
    g.lost_after_ms = static_cast<int>(a.integer("lost_after_ms", {100, 60000, "ms"}, g.lost_after_ms));
    a.finish();
  } else if (c.driver == "v4l2") {
    auto v = n.map("v4l2");
    auto& g = c.v4l2;
    g.device = v.text("device", g.device);
    g.format = v.choice("format", {"yuyv", "mjpeg"}, g.format);
    g.width_px = static_cast<int>(v.integer("width_px", {16, 16384, "px"}, g.width_px));
    g.height_px = static_cast<int>(v.integer("height_px", {16, 16384, "px"}, g.height_px));
    g.frame_rate_hz = v.number("frame_rate_hz", {1, 240, "Hz"}, g.frame_rate_hz);
    v.finish();
  }
  n.finish();
}

namespace {

can::SignalSpec parse_signal(config::Node& n) {
  can::SignalSpec s;
  s.present = true;
  const std::string id = n.text("id");
  try {
    size_t used = 0;
    const unsigned long v = std::stoul(id, &used, 0);
    if (used != id.size() || v > 0x1fffffff) throw std::invalid_argument(id);
    s.id = static_cast<uint32_t>(v);
  } catch (const std::exception&) {
    throw config::Error(n.key_path("id"), id, "a CAN id, decimal or 0x-hexadecimal, up to 29 bits");
  }
  s.extended = n.boolean("extended", s.id > 0x7ff);
  s.start_bit = static_cast<int>(n.integer("start_bit", {0, 511}));
  s.length_bits = static_cast<int>(n.integer("length_bits", {1, 64}));
  s.little_endian = n.choice("byte_order", {"little", "big"}, std::string("little")) == "little";
  s.is_signed = n.boolean("signed", false);
  s.scale = n.number("scale", {-1e9, 1e9}, 1.0);
  s.offset = n.number("offset", {-1e9, 1e9}, 0.0);
  return s;
}

}  // namespace

void parse_can_odometry(config::Node& odom, const std::string& driver, CanOdometryConfig& c) {
  if (driver == "socketcan") {
    auto n = odom.map("socketcan");
    c.socketcan.interface = n.text("interface", c.socketcan.interface);
    c.socketcan.reopen_ms = static_cast<int>(n.integer("reopen_ms", {10, 60000, "ms"}, c.socketcan.reopen_ms));
    n.finish();
  } else {
    auto n = odom.map("candump");
    c.candump.file = n.text("file");
    c.candump.recorded_pace = n.choice("pace", {"recorded", "fast"}, std::string("recorded")) == "recorded";
    c.candump.recorded_stamps = n.choice("timestamps", {"recorded", "now"}, std::string("recorded")) == "recorded";
    c.candump.loop = n.boolean("loop", false);
    n.finish();
  }
  auto l = odom.map("layout");
  auto& y = c.layout;
  y.start_chainage_m = l.number("start_chainage_m", {-1e7, 1e7, "m"}, y.start_chainage_m);
  y.pulses_per_m = l.number("pulses_per_m", {0.001, 1e6, "pulses/m"}, y.pulses_per_m);
  y.standstill_m_s = l.number("standstill_m_s", {0, 5, "m/s"}, y.standstill_m_s);
  y.max_speed_m_s = l.number("max_speed_m_s", {1, 200, "m/s"}, y.max_speed_m_s);
  if (auto t = l.optional_map("tachometer")) {
    y.pulses = parse_signal(*t);
    t->finish();
  }
  if (auto s = l.optional_map("speed")) {
    y.speed = parse_signal(*s);
    s->finish();
  }
  if (auto d = l.optional_map("direction")) {
    y.direction = parse_signal(*d);
    y.direction_forward = static_cast<uint64_t>(d->integer("forward", {0, 1e15}, 1));
    y.direction_reverse = static_cast<uint64_t>(d->integer("reverse", {0, 1e15}, 2));
    d->finish();
  }
  if (auto arm = odom.optional_map("arm")) {
    c.arm.present = true;
    auto actuators = arm->list("retraction_mm");
    if (actuators.empty() || actuators.size() > 4) {
      throw config::Error(arm->key_path("retraction_mm"), std::to_string(actuators.size()) + " signals", "1 to 4 signals (arm, antennas 1-3)");
    }
    for (size_t i = 0; i < actuators.size(); ++i) {
      c.arm.retraction_mm[i] = parse_signal(actuators[i]);
      actuators[i].finish();
    }
    if (auto s = arm->optional_map("state")) {
      c.arm.controller_state = parse_signal(*s);
      s->finish();
    }
    if (auto h = arm->optional_map("heartbeat")) {
      c.arm.heartbeat = parse_signal(*h);
      h->finish();
    }
    c.arm.max_retraction_mm = arm->number("max_retraction_mm", {1, 1e5, "mm"}, c.arm.max_retraction_mm);
    arm->finish();
  }
  if (!y.pulses.present && !y.speed.present) {
    throw config::Error(l.key_path("tachometer"), "<missing>", "a tachometer or a speed signal (the train's motion)");
  }
  l.finish();
  std::vector<const can::SignalSpec*> signals{&y.pulses, &y.speed, &y.direction, &c.arm.controller_state, &c.arm.heartbeat};
  for (const auto& s : c.arm.retraction_mm) signals.push_back(&s);
  for (const auto* s : signals) {
    if (!s->present) continue;
    const std::pair<uint32_t, bool> id{s->id, s->extended};
    if (std::find(c.socketcan.ids.begin(), c.socketcan.ids.end(), id) == c.socketcan.ids.end()) c.socketcan.ids.push_back(id);
  }
}

void resolve_can_paths(CanOdometryConfig& c, const std::string& dir) { c.candump.file = resolve(c.candump.file, dir); }

void parse_ptp(config::Node& n, timing::PtpMonitorConfig& c) {
  c.uds_path = n.text("uds_address", c.uds_path);
  if (c.uds_path.size() > 100) throw config::Error(n.key_path("uds_address"), c.uds_path, "a socket path of at most 100 characters");
  c.domain = static_cast<int>(n.integer("domain", {0, 127}, c.domain));
  c.clock_step_threshold_ns = n.integer("clock_step_threshold_ms", {1, 10000, "ms"}, c.clock_step_threshold_ns / 1'000'000) * 1'000'000;
  c.offset_warn_ns = n.integer("offset_warn_us", {1, 10'000'000, "us"}, c.offset_warn_ns / 1000) * 1000;
  n.finish();
}

void resolve_lidar_paths(LidarDriverConfigs& c, const std::string& dir) {
  c.ouster.metadata = resolve(c.ouster.metadata, dir);
  c.pcap.file = resolve(c.pcap.file, dir);
  c.pcap.metadata = resolve(c.pcap.metadata, dir);
}

}  // namespace tg::head
