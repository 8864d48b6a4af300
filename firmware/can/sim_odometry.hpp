// The "sim" odometry driver: the simulated train's exact along-track motion, as CAN would report it.
#pragma once

#include "firmware/can/odometry_source.hpp"
#include "firmware/sim/motion.hpp"

namespace tg::can {

class SimOdometry final : public OdometrySource {
 public:
  explicit SimOdometry(const sim::ConstantSpeedMotion& motion) : motion_(motion) {}
  std::optional<tg::odometry> sample(int64_t now_ns) override {
    tg::odometry m{};
    m.timestamp_ns = now_ns;
    m.source = "sim";
    m.chainage_m = motion_.chainage_at(now_ns);
    m.speed_m_s = motion_.speed_m_s;
    m.direction = motion_.speed_m_s < 0.01 ? tg::odometry::DIRECTION_STANDSTILL
                  : motion_.direction > 0  ? tg::odometry::DIRECTION_FORWARD
                                           : tg::odometry::DIRECTION_REVERSE;
    m.pulse_count = 0;
    m.valid = true;
    return m;
  }
  std::string driver() const override { return "sim"; }

 private:
  sim::ConstantSpeedMotion motion_;
};

}  // namespace tg::can
