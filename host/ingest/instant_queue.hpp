// Assembled frames grouped by instant, for one pipeline cycle per instant. The heads share one PTP
// clock and frame rate, so their frames of an instant end together and arrive a few milliseconds
// apart. A cycle started on the first of them and repeated on the next runs the whole risk detection
// twice on nearly the same dense map: a host with two or three heads spent half its time doing that,
// and fell behind on a loaded machine. So the newest instant waits until every live head has
// delivered its frame of it, or at most `wait_ns`; older instants (a host that has fallen behind) are
// released at once. Pure: time is passed in.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "host/ingest/frame_assembler.hpp"

namespace tg::ingest {

struct InstantQueueConfig {
  int64_t same_instant_ns = 50'000'000;  // frames whose ends are this close belong to one instant
  int64_t wait_ns = 30'000'000;          // longest the newest instant waits for the other heads
  int64_t alive_ns = 1'000'000'000;      // a head whose last frame came longer ago is not waited for
};

class InstantQueue {
 public:
  InstantQueue(std::vector<std::string> heads, InstantQueueConfig config);
  void push(AssembledFrame frame, int64_t now_ns);
  // The instants ready for a cycle, oldest first; each holds at most one frame per head, in end order.
  std::vector<std::vector<AssembledFrame>> pop_ready(int64_t now_ns);
  size_t pending() const { return pending_.size(); }
  // Newest instants released with every live head's frame, and released incomplete after wait_ns.
  int64_t instants_complete() const { return complete_; }
  int64_t instants_timed_out() const { return timed_out_; }

 private:
  struct Pending {
    AssembledFrame frame;
    int64_t arrived_ns;
  };
  std::vector<std::string> heads_;
  InstantQueueConfig config_;
  std::vector<Pending> pending_;
  std::map<std::string, int64_t> last_arrival_ns_;
  bool released_any_ = false;
  int64_t released_end_ns_ = 0;  // end of the newest frame released
  int64_t complete_ = 0, timed_out_ = 0;
};

}  // namespace tg::ingest
