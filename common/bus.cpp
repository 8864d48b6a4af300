#include "common/bus.hpp"

#include <spdlog/spdlog.h>

#include <stdexcept>

namespace tg {

Bus::Bus(const std::string& url) : url_(url), lcm_(url) {
  if (!lcm_.good()) {
    throw std::runtime_error("LCM could not start on '" + url +
                             "' (check the URL; multicast needs a route, e.g. 'ip route add 224.0.0.0/4 dev lo')");
  }
}

Bus::~Bus() = default;

void Bus::on_raw(const lcm::ReceiveBuffer* rb, const std::string& channel, Subscription* sub) {
  Bus& bus = *sub->bus;
  auto& c = bus.counters_[channel];
  if (sub->decode_and_call(rb, channel, clock::monotonic_ns())) {
    ++c.received;
  } else {
    ++c.malformed;
    // Log the first and then every 100th, so a flood of bad messages cannot flood the log.
    if (c.malformed == 1 || c.malformed % 100 == 0) {
      spdlog::warn("dropped {} malformed message(s) on {} ({} bytes, not the expected type)", c.malformed, channel,
                   rb->data_size);
    }
  }
}

int Bus::handle(int timeout_ms) {
  // handleTimeout dispatches one message per call; drain what is queued, then return.
  int handled = 0;
  int r = lcm_.handleTimeout(timeout_ms);
  while (r > 0) {
    ++handled;
    r = lcm_.handleTimeout(0);
  }
  return r < 0 ? -1 : handled;
}

int64_t Bus::malformed_total() const {
  int64_t n = 0;
  for (const auto& [ch, c] : counters_) n += c.malformed;
  return n;
}

}  // namespace tg
