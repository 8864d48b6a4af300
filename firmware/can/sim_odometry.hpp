// The "sim" odometry driver: the simulated train's along-track motion as a CAN wheel tachometer
// reports it, with the scenario's odometry errors (scale error, slip, pulse quantisation;
// firmware/sim/odometry_model.hpp), stamped with the simulated (time-scaled) PTP time.
#pragma once

#include "firmware/can/odometry_source.hpp"
#include "firmware/sim/motion.hpp"
#include "firmware/sim/odometry_model.hpp"

namespace tg::can {

class SimOdometry final : public OdometrySource {
 public:
  explicit SimOdometry(const sim::ConstantSpeedMotion& motion, const sim::OdometryErrors& errors = {})
      : motion_(motion), model_(motion, errors) {}
  // now_ns: the wall-clock PTP time; the sample carries the simulated time it stands for.
  std::optional<tg::odometry> sample(int64_t now_ns) override {
    const int64_t t = motion_.sim_time_ns(now_ns);
    const sim::OdometryReading r = model_.at(t);
    tg::odometry m{};
    m.timestamp_ns = t;
    m.source = "sim";
    m.chainage_m = r.chainage_m;
    m.speed_m_s = r.speed_m_s;
    m.direction = r.direction == 0  ? tg::odometry::DIRECTION_STANDSTILL
                  : r.direction > 0 ? tg::odometry::DIRECTION_FORWARD
                                    : tg::odometry::DIRECTION_REVERSE;
    m.pulse_count = r.pulse_count;
    m.valid = true;
    return m;
  }
  std::string driver() const override { return "sim"; }

 private:
  sim::ConstantSpeedMotion motion_;
  sim::OdometryModel model_;
};

}  // namespace tg::can
