// tg-host's configuration, validated at start (see deploy/config/*/host.yaml and host/README.md).
#pragma once

#include <string>
#include <vector>

#include "host/ingest/frame_assembler.hpp"
#include "host/ingest/instant_queue.hpp"
#include "host/output/modbus_link.hpp"
#include "host/pipeline/pipeline.hpp"
#include "host/safety/failsafe_monitor.hpp"

namespace tg::host {

struct HeadEntry {
  std::string id;
  int end = 1;  // +1 end A (looks forward), -1 end B
};

struct HostConfig {
  std::string lcm_url;
  std::string log_level;
  std::vector<HeadEntry> heads;
  ingest::AssemblerConfig assembler;
  ingest::InstantQueueConfig instants;  // assembler.instant_wait_ms
  pipeline::PipelineConfig pipeline;
  safety::SafetyConfig safety;
  bool modbus_enabled = true;
  output::ModbusLinkConfig modbus;
  int frame_pairing_ms = 200;  // frames of other heads at most this much older join a cycle
};

HostConfig parse_host_config(config::Node& root);
HostConfig load_host_config(const std::string& path);

}  // namespace tg::host
