#include "common/config.hpp"
#include "host/output/modbus_link.hpp"

namespace tg::output {

ModbusLinkConfig parse_modbus_config(config::Node& n) {
  ModbusLinkConfig c;
  c.host = n.text("host", c.host);
  c.port = static_cast<int>(n.integer("port", {1, 65535}, c.port));
  c.unit_id = static_cast<int>(n.integer("unit_id", {0, 247}, c.unit_id));
  c.response_timeout_ms = static_cast<int>(n.integer("response_timeout_ms", {5, 5000, "ms"}, c.response_timeout_ms));
  c.cycle_ms = static_cast<int>(n.integer("cycle_ms", {5, 1000, "ms"}, c.cycle_ms));
  c.reconnect_min_ms = static_cast<int>(n.integer("reconnect_min_ms", {10, 60000, "ms"}, c.reconnect_min_ms));
  c.reconnect_max_ms = static_cast<int>(n.integer("reconnect_max_ms", {10, 600000, "ms"}, c.reconnect_max_ms));
  c.command_max_age_ms = static_cast<int>(n.integer("command_max_age_ms", {10, 10000, "ms"}, c.command_max_age_ms));
  if (c.reconnect_max_ms < c.reconnect_min_ms) {
    throw config::Error(n.key_path("reconnect_max_ms"), std::to_string(c.reconnect_max_ms),
                        "at least reconnect_min_ms (" + std::to_string(c.reconnect_min_ms) + ")");
  }
  n.finish();
  return c;
}

}  // namespace tg::output
