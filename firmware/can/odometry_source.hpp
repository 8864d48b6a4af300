// The interface of odometry drivers (sim now; socketcan and candump behind the same seam).
#pragma once

#include <tg/odometry.hpp>

#include <cstdint>
#include <optional>
#include <string>

namespace tg::can {

class OdometrySource {
 public:
  virtual ~OdometrySource() = default;
  // The odometry sample for PTP time now_ns, if one is available.
  virtual std::optional<tg::odometry> sample(int64_t now_ns) = 0;
  virtual std::string driver() const = 0;
};

}  // namespace tg::can
