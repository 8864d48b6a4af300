#include "firmware/head/sources.hpp"

#include <stdexcept>

#include "common/config.hpp"

#include "firmware/can/sim_odometry.hpp"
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
      throw config::Error("lidar.pcap.decoder", p.decoder, "a decoder built into this tg-head (ouster)");
    }
    try {
      return std::make_unique<lidar::PcapReplaySource>(p.decoder, make, r);
    } catch (const pcap::PcapError& e) {
      throw config::Error("lidar.pcap.file", p.file, std::string("a readable pcap capture: ") + e.what());
    }
  }
  throw std::logic_error("unknown LiDAR driver '" + c.lidar.driver + "' passed validation");
}

std::unique_ptr<can::OdometrySource> make_odometry_source(const HeadConfig& c, const SimContext& sim) {
  if (c.odometry.driver == "none") return nullptr;
  if (c.odometry.driver == "sim") return std::make_unique<can::SimOdometry>(sim.motion, sim.odometry_errors);
  throw std::logic_error("unknown odometry driver '" + c.odometry.driver + "' passed validation");
}

}  // namespace tg::head
