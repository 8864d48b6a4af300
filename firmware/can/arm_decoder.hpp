// Arm state from CAN, per a frame layout in the configuration (firmware/can/README.md): the measured
// retraction of each actuator and, optionally, the controller's state code and heartbeat counter.
// Published by tg-head as tg::arm_state on TG_ARM_CAN_<HEAD> (tg-host publishes TG_ARM_STATE from
// Modbus; the CAN copy lets the host cross-check the controller). Pure.
#pragma once

#include <tg/arm_state.hpp>

#include <array>
#include <optional>

#include "firmware/can/odometry_decoder.hpp"

namespace tg::can {

struct ArmLayout {
  std::array<SignalSpec, 4> retraction_mm;  // physical unit mm after scale/offset; absent actuators stay 0
  SignalSpec controller_state;              // raw value = tg::arm_state::CONTROLLER_* (0-4); others are UNKNOWN
  SignalSpec heartbeat;                     // the controller's own counter
  double max_retraction_mm = 2000;          // beyond is implausible
  bool present = false;
};

class ArmDecoder {
 public:
  explicit ArmDecoder(ArmLayout layout) : layout_(layout) {
    state_.controller_state = tg::arm_state::CONTROLLER_UNKNOWN;  // until the controller says otherwise
  }
  bool wants(const CanFrame& f) const;
  // True when the frame updated the state.
  bool add(const CanFrame& f);
  std::optional<tg::arm_state> latest() const { return latest_; }
  int64_t implausible() const { return implausible_; }

 private:
  ArmLayout layout_;
  std::optional<tg::arm_state> latest_;
  tg::arm_state state_{};
  int64_t implausible_ = 0;
};

}  // namespace tg::can
