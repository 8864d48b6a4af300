// What a CAN wheel tachometer reports of the simulated train's motion, with the errors a real one has:
// a scale error (worn or mis-calibrated wheel diameter), slip under traction and braking (the wheel
// turns more, or less, than the train moves), and quantisation to whole pulses (chainage in steps of
// 1 / pulses_per_m, speed from pulses counted over a window). A pure function of time: every process
// that asks gets the same reading.
#pragma once

#include <cstdint>

#include "firmware/sim/motion.hpp"

namespace tg::sim {

struct OdometryErrors {
  double scale_error = 0.0;         // reported distance = (1 + scale_error) x true distance
  double pulses_per_m = 0.0;        // tachometer resolution; 0: no quantisation
  double slip_fraction = 0.0;       // wheel over-reads by this fraction accelerating, under-reads braking
  double slip_full_at_m_s2 = 0.5;   // slip grows with |acceleration| and is full from this on
  double speed_window_s = 0.1;      // speed is the pulse count difference over this window
  double standstill_m_s = 0.05;     // slower than this reads as standstill
};

struct OdometryReading {
  double chainage_m = 0;      // as the tachometer has it
  double speed_m_s = 0;       // >= 0
  int direction = 0;          // +1 forward, -1 reverse, 0 standstill
  int64_t pulse_count = 0;    // signed pulse count since the epoch (quadrature: reverse counts down)
};

class OdometryModel {
 public:
  OdometryModel(const ConstantSpeedMotion& motion, const OdometryErrors& errors);
  OdometryReading at(int64_t t_ns) const;
  // Signed distance the wheel has turned through since the epoch, before quantisation, m.
  double wheel_distance_m(int64_t t_ns) const;
  const OdometryErrors& errors() const { return errors_; }

 private:
  double slip_factor(double a, double v) const;
  ConstantSpeedMotion motion_;
  OdometryErrors errors_;
};

}  // namespace tg::sim
