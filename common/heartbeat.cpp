#include "common/heartbeat.hpp"

#include <unistd.h>

#include <proto/channels.hpp>

namespace tg {

HeartbeatPublisher::HeartbeatPublisher(Bus& bus, std::string process, std::string channel_kind,
                                       std::string instance, int64_t period_ns)
    : bus_(bus), channel_(channel::heartbeat(channel_kind, instance)), period_ns_(period_ns) {
  msg_.process = std::move(process);
  msg_.instance = std::move(instance);
  msg_.pid = static_cast<int32_t>(getpid());
  msg_.sequence = 0;
  msg_.ptp_port_state = tg::heartbeat::PTP_UNKNOWN;
  msg_.ptp_offset_ns = 0;
}

void HeartbeatPublisher::tick(int8_t state, const std::string& detail, bool force) {
  const int64_t now = clock::monotonic_ns();
  if (!force && now - last_ns_ < period_ns_) return;
  // Keep the nominal rate even when the caller's loop wakes up late; resynchronise after a stall.
  last_ns_ = now - last_ns_ > 2 * period_ns_ ? now : last_ns_ + period_ns_;
  msg_.timestamp_ns = clock::now_ns();
  msg_.state = state;
  msg_.detail = detail;
  bus_.publish(channel_, msg_);
  ++msg_.sequence;
}

}  // namespace tg
