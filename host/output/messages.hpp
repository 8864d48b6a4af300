// Turns a pipeline cycle into what leaves tg-host: the LCM messages and the Modbus host block.
#pragma once

#include <tg/obstacle_list.hpp>
#include <tg/risk_decision.hpp>

#include <string>

#include "host/pipeline/pipeline.hpp"
#include "proto/modbus_map.hpp"

namespace tg::output {

tg::obstacle_list to_obstacle_list(const pipeline::CycleOutput& cycle, int64_t cycle_number);
tg::risk_decision to_risk_decision(const pipeline::CycleOutput& cycle, int64_t cycle_number);
// failsafe_reasons != 0 replaces the command by the fail-safe one (the obstacle report stays).
modbus_map::HostCommand to_host_command(const pipeline::CycleOutput& cycle, uint16_t sequence, uint16_t failsafe_reasons);

}  // namespace tg::output
