// The one LCM wrapper: publish and subscribe typed messages; a message that does not decode (wrong
// type, truncated, trailing bytes) is counted per channel and dropped, never passed on or fatal.
#pragma once

#include <lcm/lcm-cpp.hpp>

#include <cstdint>
#include <exception>
#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "common/clock.hpp"

namespace tg {

class Bus {
 public:
  static constexpr int kSubscriptionQueueMessages = 1000;

  struct ChannelCounters {
    int64_t received = 0;   // messages decoded and handed on
    int64_t malformed = 0;  // messages dropped because they did not decode as the subscribed type
  };

  // url: an LCM URL, e.g. "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=8388608". Throws when LCM
  // cannot start (bad URL, no multicast route), naming the URL.
  explicit Bus(const std::string& url);
  ~Bus();
  Bus(const Bus&) = delete;
  Bus& operator=(const Bus&) = delete;

  template <class Msg>
  void publish(std::string_view channel, const Msg& msg) {
    lcm_.publish(std::string(channel), &msg);
  }

  // handler(channel, message, receive_monotonic_ns). channel is a regular expression (LCM's rule:
  // implicitly anchored at both ends).
  template <class Msg>
  void subscribe(std::string_view channel,
                 std::function<void(const std::string&, const Msg&, int64_t)> handler) {
    auto sub = std::make_unique<Subscription>();
    sub->bus = this;
    sub->decode_and_call = [h = std::move(handler)](const lcm::ReceiveBuffer* rb, const std::string& ch,
                                                    int64_t recv_ns) {
      Msg msg;
      int used = -1;
      try {
        used = msg.decode(rb->data, 0, rb->data_size);
      } catch (const std::exception&) {
        // LCM 1.3.1's generated decoders throw (std::length_error) on a string length of 0 or less
        // (found by tests/fuzz/fuzz_lcm): a malformed message, not a reason to terminate.
        return false;
      }
      if (used < 0 || static_cast<uint32_t>(used) != rb->data_size) return false;
      h(ch, msg, recv_ns);
      return true;
    };
    lcm::Subscription* lcm_sub = lcm_.subscribeFunction(std::string(channel), &Bus::on_raw, sub.get());
    // LCM queues at most 30 undelivered messages per subscription and drops the rest; one LiDAR frame
    // is 36 chunks (a 128-beam Ouster) and a busy handler lets a few frames pile up.
    if (lcm_sub != nullptr) lcm_sub->setQueueCapacity(kSubscriptionQueueMessages);
    subscriptions_.push_back(std::move(sub));
  }

  // Dispatches messages for up to timeout_ms; returns the number handled (>= 0), or -1 on LCM failure.
  int handle(int timeout_ms);

  const std::map<std::string, ChannelCounters>& counters() const { return counters_; }
  int64_t malformed_total() const;
  const std::string& url() const { return url_; }

 private:
  struct Subscription {
    Bus* bus = nullptr;
    std::function<bool(const lcm::ReceiveBuffer*, const std::string&, int64_t)> decode_and_call;
  };
  static void on_raw(const lcm::ReceiveBuffer* rb, const std::string& channel, Subscription* sub);

  std::string url_;
  lcm::LCM lcm_;
  std::vector<std::unique_ptr<Subscription>> subscriptions_;
  std::map<std::string, ChannelCounters> counters_;
};

// The default URL: multicast that stays on this machine (ttl=0), with a receive buffer large enough
// for a burst of LiDAR chunks. On the train's LAN deploy sets ttl=1.
inline constexpr std::string_view kDefaultLcmUrl = "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=16777216";

}  // namespace tg
