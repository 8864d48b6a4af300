#include "host/ingest/instant_queue.hpp"

#include <algorithm>

namespace tg::ingest {
namespace {
int64_t end_ns(const AssembledFrame& f) { return f.start_ns + f.duration_ns; }
}  // namespace

InstantQueue::InstantQueue(std::vector<std::string> heads, InstantQueueConfig config)
    : heads_(std::move(heads)), config_(config) {}

void InstantQueue::push(AssembledFrame frame, int64_t now_ns) {
  last_arrival_ns_[frame.head_id] = now_ns;
  pending_.push_back({std::move(frame), now_ns});
}

std::vector<std::vector<AssembledFrame>> InstantQueue::pop_ready(int64_t now_ns) {
  std::vector<std::vector<AssembledFrame>> out;
  if (pending_.empty()) return out;
  std::stable_sort(pending_.begin(), pending_.end(),
                   [](const Pending& a, const Pending& b) { return end_ns(a.frame) < end_ns(b.frame); });
  // Instants: consecutive frames within same_instant_ns of the first, one per head.
  std::vector<std::pair<size_t, size_t>> groups;
  size_t newest_first = 0, newest_last = 0;
  for (size_t first = 0; first < pending_.size();) {
    size_t last = first + 1;
    auto distinct_head = [&](size_t k) {
      for (size_t g = first; g < k; ++g)
        if (pending_[g].frame.head_id == pending_[k].frame.head_id) return false;
      return true;
    };
    while (last < pending_.size() && end_ns(pending_[last].frame) - end_ns(pending_[first].frame) <= config_.same_instant_ns &&
           distinct_head(last)) {
      ++last;
    }
    groups.emplace_back(first, last);
    newest_first = first;
    newest_last = last;
    first = last;
  }
  // The newest instant waits for every live head that has not delivered its frame of it yet.
  size_t release = groups.size();
  {
    const size_t first = newest_first, last = newest_last;
    bool complete = true;
    for (const auto& h : heads_) {
      const auto seen = last_arrival_ns_.find(h);
      if (seen == last_arrival_ns_.end() || now_ns - seen->second > config_.alive_ns) continue;  // not live
      bool in = false;
      for (size_t g = first; g < last; ++g) in = in || pending_[g].frame.head_id == h;
      complete = complete && in;
    }
    int64_t oldest_arrival = now_ns;
    for (size_t g = first; g < last; ++g) oldest_arrival = std::min(oldest_arrival, pending_[g].arrived_ns);
    // A late frame of an instant already released has nothing left to wait for.
    const bool late = released_any_ && end_ns(pending_[first].frame) - released_end_ns_ <= config_.same_instant_ns;
    if (!complete && !late && now_ns - oldest_arrival < config_.wait_ns) {
      release = groups.size() - 1;
    } else {
      ++(complete ? complete_ : timed_out_);
    }
  }
  if (release == 0) return out;
  for (size_t k = 0; k < release; ++k) {
    std::vector<AssembledFrame> instant;
    for (size_t g = groups[k].first; g < groups[k].second; ++g) instant.push_back(std::move(pending_[g].frame));
    out.push_back(std::move(instant));
  }
  released_end_ns_ = released_any_ ? std::max(released_end_ns_, end_ns(out.back().back())) : end_ns(out.back().back());
  released_any_ = true;
  pending_.erase(pending_.begin(), pending_.begin() + static_cast<long>(groups[release - 1].second));
  return out;
}

}  // namespace tg::ingest
