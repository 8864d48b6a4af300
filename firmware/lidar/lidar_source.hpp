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
  int64_t mismatched = 0;    // packets that disagree with the configuration (e.g. Ouster metadata), used anyway
  int64_t clock_steps = 0;   // jumps of the device clock against PTP time (see firmware/time/clock_mapper.hpp)
  std::string last_problem;  // the latest malformed / mismatched / lost event, for device_status.detail
};

class LidarSource {
 public:
  virtual ~LidarSource() = default;
  // Waits up to timeout_ms for the next complete frame.
  virtual std::optional<LidarFrame> next_frame(int timeout_ms) = 0;
  virtual SourceCounters counters() const = 0;
  virtual std::string driver() const = 0;
  virtual std::string device() const = 0;
  // True when the source has nothing more to give (a replay that reached the end of its file).
  virtual bool finished() const { return false; }
};

}  // namespace tg::lidar
