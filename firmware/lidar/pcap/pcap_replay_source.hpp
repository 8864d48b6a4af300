// The "pcap" LiDAR driver: replays the UDP payloads of a capture into a PacketDecoder (ouster,
// livox), at the recorded pace or as fast as possible. Time stamps: "recorded" takes each datagram's
// capture time as its arrival (frame times then follow the capture, reproducibly), "now" takes the
// replay time (the capture plays as if live). At the end of the file: stay idle, loop, or report
// finished (tg-head then stops).
#pragma once

#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "firmware/lidar/lidar_source.hpp"
#include "firmware/lidar/packet_decoder.hpp"
#include "firmware/lidar/pcap/pcap_reader.hpp"

namespace tg::lidar {

struct PcapReplayConfig {
  std::string file;
  enum class Pace { kRecorded, kFast } pace = Pace::kRecorded;
  enum class Stamps { kRecorded, kNow } stamps = Stamps::kRecorded;
  enum class AtEnd { kIdle, kLoop, kExit } at_end = AtEnd::kIdle;
  double speed = 1.0;  // kRecorded pace: 2 plays twice as fast
};

class PcapReplaySource final : public LidarSource {
 public:
  // make_decoder is called at the start and at every loop, so each pass begins with a fresh decoder.
  PcapReplaySource(std::string decoder_name, std::function<std::unique_ptr<PacketDecoder>()> make_decoder,
                   PcapReplayConfig config);
  std::optional<LidarFrame> next_frame(int timeout_ms) override;
  SourceCounters counters() const override;
  std::string driver() const override { return "pcap"; }
  std::string device() const override { return config_.file + " (" + decoder_name_ + ")"; }
  bool finished() const override { return finished_; }

 private:
  void open();
  std::string decoder_name_;
  std::function<std::unique_ptr<PacketDecoder>()> make_decoder_;
  PcapReplayConfig config_;
  std::unique_ptr<pcap::PcapReader> reader_;
  std::unique_ptr<PacketDecoder> decoder_;
  std::vector<uint16_t> ports_;
  SourceCounters previous_passes_;
  int64_t loops_ = 0;
  int64_t first_capture_ns_ = -1, replay_start_monotonic_ns_ = 0;
  int64_t skipped_ = 0;
  bool at_end_ = false, finished_ = false;
  std::optional<pcap::UdpDatagram> held_;  // read but not yet due
  std::vector<LidarFrame> ready_;
  std::deque<LidarFrame> queue_;
};

}  // namespace tg::lidar
