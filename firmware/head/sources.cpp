#include "firmware/head/sources.hpp"

#include <stdexcept>

#include "common/config.hpp"

#include "firmware/camera/aravis_source.hpp"
#include "firmware/camera/v4l2_source.hpp"
#include "firmware/can/sim_odometry.hpp"
#include "firmware/lidar/livox/livox_source.hpp"
#include "firmware/lidar/ouster/ouster_decoder.hpp"
#include "firmware/lidar/pcap/pcap_replay_source.hpp"
#include "firmware/lidar/sim_source.hpp"
#include "firmware/lidar/udp_source.hpp"

namespace tg::head {
namespace {

std::optional<timing::DeviceClock> device_clock(const std::string& name) {
  if (name == "ptp") return timing::DeviceClock::kPtp;
  if (name == "free") return timing::DeviceClock::kFree;
  return std::nullopt;  // auto: the decoder decides from what the device reports
}

// A metadata file that cannot be read is a configuration error (exit 2), named by its key.
lidar::ouster::Metadata ouster_metadata(const std::string& key, const std::string& path) {
  try {
    return lidar::ouster::load_metadata(path);
  } catch (const lidar::ouster::MetadataError& e) {
    throw config::Error(key, path, std::string("readable Ouster sensor metadata: ") + e.what());
  }
}

lidar::livox::LivoxDecoderConfig livox_decoder_config(const LivoxDriverConfig& l) {
  lidar::livox::LivoxDecoderConfig d;
  d.data_port = static_cast<uint16_t>(l.data_port);
  d.imu_port = static_cast<uint16_t>(l.imu_port);
  d.frame_period_ns = static_cast<int64_t>(l.frame_period_ms) * 1'000'000;
  d.firing_rate_hz = l.firing_rate_hz;
  d.drop_noise_at_or_above = l.drop_noise == "high" ? 1 : l.drop_noise == "moderate" ? 2 : 0;
  using TS = lidar::livox::TimestampType;
  if (l.timestamp == "none") d.expected_timestamp = TS::kNone;
  if (l.timestamp == "ptp") d.expected_timestamp = TS::kPtp;
  if (l.timestamp == "pps_gps") d.expected_timestamp = TS::kPpsGps;
  if (l.timestamp == "pps") d.expected_timestamp = TS::kPps;
  return d;
}

}  // namespace

std::unique_ptr<lidar::LidarSource> make_lidar_source(const HeadConfig& c, const SimContext& sim) {
  if (c.lidar.driver == "sim") {
    if (sim.world == nullptr) throw std::logic_error("sim LiDAR without a scenario");
    return std::make_unique<lidar::SimSource>(*sim.world, c.lidar.sim, c.lidar.vehicle_from_lidar, sim.motion);
  }
  if (c.lidar.driver == "ouster") {
    const auto& o = c.lidar.drivers.ouster;
    auto decoder = std::make_unique<lidar::ouster::OusterDecoder>(ouster_metadata("lidar.ouster.metadata", o.metadata),
                                                                  device_clock(o.clock), static_cast<uint16_t>(o.udp_port));
    return std::make_unique<lidar::UdpSource>("ouster", std::move(decoder),
                                              lidar::UdpReceiverConfig{o.bind_address, o.receive_buffer_bytes}, o.silence_ms);
  }
  if (c.lidar.driver == "pcap") {
    const auto& p = c.lidar.drivers.pcap;
    lidar::PcapReplayConfig r;
    r.file = p.file;
    r.pace = p.pace == "fast" ? lidar::PcapReplayConfig::Pace::kFast : lidar::PcapReplayConfig::Pace::kRecorded;
    r.speed = p.speed;
    r.stamps = p.timestamps == "now" ? lidar::PcapReplayConfig::Stamps::kNow : lidar::PcapReplayConfig::Stamps::kRecorded;
    r.at_end = p.at_end == "loop"   ? lidar::PcapReplayConfig::AtEnd::kLoop
               : p.at_end == "exit" ? lidar::PcapReplayConfig::AtEnd::kExit
                                    : lidar::PcapReplayConfig::AtEnd::kIdle;
    std::function<std::unique_ptr<lidar::PacketDecoder>()> make;
    if (p.decoder == "ouster") {
      const auto meta = ouster_metadata("lidar.pcap.metadata", p.metadata);
      make = [meta, clock = device_clock(p.clock), port = p.udp_port] {
        return std::make_unique<lidar::ouster::OusterDecoder>(meta, clock, static_cast<uint16_t>(port));
      };
    } else {
      auto d = livox_decoder_config(c.lidar.drivers.livox);
      if (p.udp_port != 0) d.data_port = static_cast<uint16_t>(p.udp_port);
      make = [d] { return std::make_unique<lidar::livox::LivoxDecoder>(d); };
    }
    try {
      return std::make_unique<lidar::PcapReplaySource>(p.decoder, make, r);
    } catch (const pcap::PcapError& e) {
      throw config::Error("lidar.pcap.file", p.file, std::string("a readable pcap capture: ") + e.what());
    }
  }
  if (c.lidar.driver == "livox") {
    const auto& l = c.lidar.drivers.livox;
    lidar::livox::LivoxSourceConfig s;
    s.broadcast_code = l.broadcast_code;
    s.device_ip = l.device_ip;
    s.host_ip = l.host_ip;
    s.bind_address = l.bind_address;
    s.broadcast_port = static_cast<uint16_t>(l.broadcast_port);
    s.device_cmd_port = static_cast<uint16_t>(l.device_command_port);
    s.cmd_port = static_cast<uint16_t>(l.command_port);
    s.data_port = static_cast<uint16_t>(l.data_port);
    s.imu_port = static_cast<uint16_t>(l.imu_port);
    s.return_mode = l.return_mode == "dual"        ? lidar::livox::ReturnMode::kDual
                    : l.return_mode == "strongest" ? lidar::livox::ReturnMode::kStrongest
                                                   : lidar::livox::ReturnMode::kFirst;
    s.imu_rate_hz = l.imu_rate_hz;
    s.heartbeat_ms = l.heartbeat_ms;
    s.lost_after_ms = l.lost_after_ms;
    s.receive_buffer_bytes = l.receive_buffer_bytes;
    if (l.check_extrinsic) {
      s.expected_extrinsic = lidar::livox::Extrinsic{
          static_cast<float>(l.extrinsic_rpy_deg[0]), static_cast<float>(l.extrinsic_rpy_deg[1]),
          static_cast<float>(l.extrinsic_rpy_deg[2]), static_cast<int32_t>(l.extrinsic_xyz_mm[0]),
          static_cast<int32_t>(l.extrinsic_xyz_mm[1]), static_cast<int32_t>(l.extrinsic_xyz_mm[2])};
    }
    s.decoder = livox_decoder_config(l);
    return std::make_unique<lidar::livox::LivoxSource>(s);
  }
  throw std::logic_error("unknown LiDAR driver '" + c.lidar.driver + "' passed validation");
}

std::unique_ptr<camera::CameraSource> make_camera_source(const HeadConfig& c, const SimContext& sim) {
  const auto& cam = c.camera;
  if (cam.driver == "none") return nullptr;
  if (cam.driver == "sim") {
    if (sim.world == nullptr) throw std::logic_error("sim camera without a scenario");
    return std::make_unique<sim::SimCamera>(*sim.world, cam.sim, cam.vehicle_from_camera, sim.motion);
  }
#ifdef TG_HAVE_ARAVIS
  if (cam.driver == "aravis") return std::make_unique<camera::AravisSource>(cam.aravis);
#endif
  if (cam.driver == "v4l2") return std::make_unique<camera::V4l2Source>(cam.v4l2);
  throw config::Error("camera.driver", cam.driver, "a camera driver built into this tg-head");
}

std::unique_ptr<can::OdometrySource> make_odometry_source(const HeadConfig& c, const SimContext& sim) {
  if (c.odometry.driver == "none") return nullptr;
  if (c.odometry.driver == "sim") return std::make_unique<can::SimOdometry>(sim.motion, sim.odometry_errors);
  if (c.odometry.driver == "socketcan") {
    return std::make_unique<can::CanOdometrySource>("socketcan", std::make_unique<can::SocketCanBus>(c.odometry.can.socketcan),
                                                    c.odometry.can.layout, c.odometry.can.arm);
  }
  if (c.odometry.driver == "candump") {
    try {
      return std::make_unique<can::CanOdometrySource>("candump", std::make_unique<can::CandumpReplay>(c.odometry.can.candump),
                                                      c.odometry.can.layout, c.odometry.can.arm);
    } catch (const std::runtime_error& e) {
      throw config::Error("odometry.candump.file", c.odometry.can.candump.file, std::string("a readable candump -L log: ") + e.what());
    }
  }
  throw std::logic_error("unknown odometry driver '" + c.odometry.driver + "' passed validation");
}

}  // namespace tg::head
