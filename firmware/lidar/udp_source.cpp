#include "firmware/lidar/udp_source.hpp"

#include "common/clock.hpp"

namespace tg::lidar {

UdpSource::UdpSource(std::string driver, std::unique_ptr<PacketDecoder> decoder, const UdpReceiverConfig& udp, int silence_ms)
    : driver_(std::move(driver)), decoder_(std::move(decoder)), receiver_(udp, decoder_->ports()), silence_ms_(silence_ms) {
  device_ = udp.bind_address + ":" + std::to_string(receiver_.bound_port(0));
}

std::optional<LidarFrame> UdpSource::next_frame(int timeout_ms) {
  const int64_t end = clock::monotonic_ns() + static_cast<int64_t>(timeout_ms) * clock::kNsPerMs;
  while (queue_.empty()) {
    const int64_t now = clock::monotonic_ns();
    if (now >= end) break;
    const int wait_ms = static_cast<int>(std::min<int64_t>((end - now) / clock::kNsPerMs + 1, 50));
    const int got = receiver_.poll(wait_ms, [&](uint16_t port, std::span<const uint8_t> payload, uint32_t, uint16_t, int64_t arrival_ns) {
      decoder_->add(port, payload, arrival_ns, ready_);
    });
    if (got > 0) {
      last_packet_monotonic_ns_ = clock::monotonic_ns();
    } else if (last_packet_monotonic_ns_ != 0 &&
               clock::monotonic_ns() - last_packet_monotonic_ns_ > static_cast<int64_t>(silence_ms_) * clock::kNsPerMs) {
      decoder_->flush(ready_);
      last_packet_monotonic_ns_ = 0;
    }
    for (auto& f : ready_) queue_.push_back(std::move(f));
    ready_.clear();
  }
  if (queue_.empty()) return std::nullopt;
  LidarFrame f = std::move(queue_.front());
  queue_.pop_front();
  return f;
}

SourceCounters UdpSource::counters() const { return decoder_->counters(); }

}  // namespace tg::lidar
