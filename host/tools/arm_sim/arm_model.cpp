#include "host/tools/arm_sim/arm_model.hpp"

#include <tg/arm_state.hpp>

#include <algorithm>
#include <cmath>

namespace tg::armsim {

ArmModel::ArmModel(ArmModelConfig config) : config_(config) {
  // Start stowed: fully retracted, as a controller powers up.
  position_mm_.fill(modbus_map::kMaxRetractionMm);
  target_mm_.fill(modbus_map::kMaxRetractionMm);
}

void ArmModel::command(const modbus_map::HostCommand& c, int64_t now_ns) {
  if (!have_host_heartbeat_ || c.heartbeat != last_host_heartbeat_) host_heartbeat_changed_ns_ = now_ns;
  have_host_heartbeat_ = true;
  last_host_heartbeat_ = c.heartbeat;
  command_ = c;
}

void ArmModel::step(int64_t now_ns) {
  const double dt_s = last_step_ns_ == 0 ? 0.0 : static_cast<double>(now_ns - last_step_ns_) * 1e-9;
  last_step_ns_ = now_ns;
  if (!frozen_) ++heartbeat_;
  const bool host_alive = have_host_heartbeat_ && now_ns - host_heartbeat_changed_ns_ <= config_.watchdog_ns;
  if (!host_alive && !watchdog_tripped_) ++watchdog_trips_;
  watchdog_tripped_ = !host_alive;
  for (int a = 0; a < modbus_map::kActuators; ++a) {
    const auto i = static_cast<size_t>(a);
    target_mm_[i] = watchdog_tripped_ || command_.failsafe ? modbus_map::kMaxRetractionMm : command_.retraction_mm[i];
    const double max_step = config_.rate_mm_s * dt_s;
    position_mm_[i] += std::clamp(target_mm_[i] - position_mm_[i], -max_step, max_step);
  }
}

modbus_map::ArmReport ArmModel::report() const {
  modbus_map::ArmReport r;
  r.heartbeat = heartbeat_;
  r.acknowledged_sequence = command_.sequence;
  bool moving = false;
  for (int a = 0; a < modbus_map::kActuators; ++a) {
    const auto i = static_cast<size_t>(a);
    r.retraction_mm[i] = static_cast<int16_t>(std::lround(position_mm_[i]));
    r.target_mm[i] = static_cast<int16_t>(std::lround(target_mm_[i]));
    moving = moving || std::abs(target_mm_[i] - position_mm_[i]) > config_.at_target_mm;
  }
  r.controller_state = watchdog_tripped_ ? tg::arm_state::CONTROLLER_SAFE
                       : moving          ? tg::arm_state::CONTROLLER_MOVING
                                         : tg::arm_state::CONTROLLER_OK;
  r.fault_code = 0;
  return r;
}

}  // namespace tg::armsim
