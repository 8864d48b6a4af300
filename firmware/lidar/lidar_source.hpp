// The interface every LiDAR driver implements (sim now; livox, ouster, pcap behind the same seam).
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "firmware/lidar/lidar_frame.hpp"

namespace tg::lidar {

struct SourceCounters {
  int64_t packets = 0;
  int64_t lost = 0;
  int64_t reordered = 0;
  int64_t malformed = 0;
  int64_t frames = 0;
  int64_t restarts = 0;
};

class LidarSource {
 public:
  virtual ~LidarSource() = default;
  // Waits up to timeout_ms for the next complete frame.
  virtual std::optional<LidarFrame> next_frame(int timeout_ms) = 0;
  virtual SourceCounters counters() const = 0;
  virtual std::string driver() const = 0;
  virtual std::string device() const = 0;
};

}  // namespace tg::lidar
