// The recent odometry samples, so that a LiDAR frame gets the train's motion at its own time (by
// timestamp, not by arrival): live and log replay then give the same result.
#pragma once

#include <tg/odometry.hpp>

#include <deque>
#include <optional>

#include "host/decision/decision.hpp"

namespace tg::ingest {

class OdometryBuffer {
 public:
  explicit OdometryBuffer(int64_t keep_ns = 5'000'000'000) : keep_ns_(keep_ns) {}
  // Returns false (and ignores the sample) when it is invalid or older than the newest one.
  bool add(const tg::odometry& m);
  // Motion at PTP time t_ns: interpolated between samples, extrapolated at the last speed up to
  // max_extrapolation_ns beyond the newest; invalid when there is nothing close enough.
  decision::Motion at(int64_t t_ns, int64_t max_extrapolation_ns = 300'000'000) const;
  size_t size() const { return samples_.size(); }

 private:
  int64_t keep_ns_;
  std::deque<tg::odometry> samples_;
};

}  // namespace tg::ingest
