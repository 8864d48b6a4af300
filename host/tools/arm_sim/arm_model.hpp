// The simulated arm controller's behaviour, without I/O: each actuator moves toward its commanded
// retraction at a limited rate; when the host's heartbeat stops changing for the watchdog time the
// controller retracts everything on its own (as a real one must) and reports CONTROLLER_SAFE.
#pragma once

#include <array>
#include <cstdint>

#include "proto/modbus_map.hpp"

namespace tg::armsim {

struct ArmModelConfig {
  double rate_mm_s = 200.0;      // actuator speed
  int64_t watchdog_ns = 500'000'000;
  double at_target_mm = 1.0;     // "at target" tolerance
};

class ArmModel {
 public:
  explicit ArmModel(ArmModelConfig config);
  // A host block was written at monotonic time now_ns.
  void command(const modbus_map::HostCommand& c, int64_t now_ns);
  // Advances the simulation to now_ns.
  void step(int64_t now_ns);
  // Makes the controller's own heartbeat stop (a hung controller), or resume.
  void freeze(bool frozen) { frozen_ = frozen; }
  modbus_map::ArmReport report() const;
  bool watchdog_tripped() const { return watchdog_tripped_; }
  int64_t watchdog_trips() const { return watchdog_trips_; }
  const modbus_map::HostCommand& last_command() const { return command_; }

 private:
  ArmModelConfig config_;
  modbus_map::HostCommand command_ = modbus_map::failsafe_command(modbus_map::kReasonStartup);
  std::array<double, modbus_map::kActuators> position_mm_{};
  std::array<double, modbus_map::kActuators> target_mm_{};
  uint16_t heartbeat_ = 0;
  uint16_t last_host_heartbeat_ = 0;
  bool have_host_heartbeat_ = false;
  int64_t host_heartbeat_changed_ns_ = 0;
  int64_t last_step_ns_ = 0;
  bool watchdog_tripped_ = true;   // until a host is heard, the arm stays retracted
  int64_t watchdog_trips_ = 0;
  bool frozen_ = false;
};

}  // namespace tg::armsim
