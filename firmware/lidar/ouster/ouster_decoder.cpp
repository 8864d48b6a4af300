#include "firmware/lidar/ouster/ouster_decoder.hpp"

#include <algorithm>

namespace tg::lidar::ouster {
namespace {

timing::ClockMapperConfig clock_config(const Metadata& meta, std::optional<timing::DeviceClock> clock) {
  timing::ClockMapperConfig c;
  c.clock = clock ? *clock : (meta.timestamp_mode == "TIME_FROM_PTP_1588" ? timing::DeviceClock::kPtp : timing::DeviceClock::kFree);
  // A column is stamped when measured and sent at most one packet later: 16 columns of 1024 at 10 Hz
  // is 1.6 ms, so a 20 ms jump is no transport delay.
  return c;
}

}  // namespace

OusterDecoder::OusterDecoder(Metadata meta, std::optional<timing::DeviceClock> clock, uint16_t lidar_port)
    : assembler_(meta), clock_(clock_config(meta, clock)),
      port_(lidar_port != 0 ? lidar_port : static_cast<uint16_t>(meta.udp_port_lidar)) {}

void OusterDecoder::add(uint16_t port, std::span<const uint8_t> payload, int64_t arrival_ptp_ns, std::vector<LidarFrame>& out) {
  if (port != port_) return;
  // Learn the clock from the packet's newest column (the one measured just before it was sent).
  if (parse_packet(assembler_.metadata(), payload, view_) == PacketError::kNone) {
    uint64_t newest = 0;
    for (int c = 0; c < view_.column_count; ++c)
      if (view_.columns[static_cast<size_t>(c)].valid) newest = std::max(newest, view_.columns[static_cast<size_t>(c)].timestamp_ns);
    if (newest != 0) clock_.map(static_cast<int64_t>(newest & 0x7fffffffffffffffULL), arrival_ptp_ns);
  }
  assembler_.add(payload, released_);
  emit(out);
}

void OusterDecoder::flush(std::vector<LidarFrame>& out) {
  assembler_.flush(released_);
  emit(out);
}

void OusterDecoder::emit(std::vector<LidarFrame>& out) {
  for (auto& f : released_) {
    f.frame.start_ns = clock_.to_ptp(f.frame.start_ns);
    out.push_back(std::move(f.frame));
  }
  released_.clear();
}

SourceCounters OusterDecoder::counters() const {
  SourceCounters c = assembler_.counters();
  c.clock_steps = clock_.steps();
  return c;
}

}  // namespace tg::lidar::ouster
