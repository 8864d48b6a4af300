// How old data is when the host uses it: frames on arrival, commands when they are handed to the
// Modbus link. The link replaces a command older than `command_max_age_ms` by the fail-safe, so the
// run summary says where that age came from: late frames (a head, the network) or a host that fell
// behind. Bounded memory for a run of any length: 1 ms bins up to 10 s, then one overflow bin.
// Pure: the caller passes the ages.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>

namespace tg::app {

class AgeHistogram {
 public:
  static constexpr int kBins = 10'000;  // 1 ms each; an age of 10 s or more goes in the overflow bin

  void add(int64_t age_ns) {
    const int64_t ms = std::max<int64_t>(0, age_ns) / 1'000'000;
    ++bins_[static_cast<size_t>(std::min<int64_t>(ms, kBins))];
    ++count_;
    max_ms_ = std::max(max_ms_, ms);
  }
  int64_t count() const { return count_; }
  int64_t max_ms() const { return max_ms_; }
  // The smallest age (whole ms, lower edge of its bin) that at least q of the samples do not exceed;
  // 0 with no samples.
  int64_t quantile_ms(double q) const {
    if (count_ == 0) return 0;
    const auto need = static_cast<int64_t>(std::max(1.0, q * static_cast<double>(count_) + 0.5 - 1e-9));
    int64_t seen = 0;
    for (int b = 0; b <= kBins; ++b) {
      seen += bins_[static_cast<size_t>(b)];
      if (seen >= need) return b;
    }
    return kBins;
  }
  // Samples strictly older than `ms` milliseconds (whole bins above it).
  int64_t older_than_ms(int64_t ms) const {
    int64_t n = 0;
    for (int64_t b = std::max<int64_t>(0, ms + 1); b <= kBins; ++b) n += bins_[static_cast<size_t>(b)];
    return n;
  }

 private:
  std::array<int64_t, kBins + 1> bins_{};
  int64_t count_ = 0;
  int64_t max_ms_ = 0;
};

}  // namespace tg::app
