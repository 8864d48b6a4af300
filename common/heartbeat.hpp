// Publishes this process's tg::heartbeat at a fixed rate on TG_HEARTBEAT_<PROCESS>[_<INSTANCE>].
#pragma once

#include <tg/heartbeat.hpp>

#include <cstdint>
#include <string>

#include "common/bus.hpp"

namespace tg {

class HeartbeatPublisher {
 public:
  // process: e.g. "tg-head"; channel_kind: the channel's process part, e.g. "HEAD".
  HeartbeatPublisher(Bus& bus, std::string process, std::string channel_kind, std::string instance,
                     int64_t period_ns = 100 * clock::kNsPerMs);
  // Publishes when the period has elapsed since the last one (or always, if force).
  void tick(int8_t state, const std::string& detail, bool force = false);
  // Extra fields (PTP state) filled by the owner before tick().
  tg::heartbeat& message() { return msg_; }

 private:
  Bus& bus_;
  std::string channel_;
  int64_t period_ns_;
  int64_t last_ns_ = 0;
  tg::heartbeat msg_{};
};

}  // namespace tg
