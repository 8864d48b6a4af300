#include "host/output/modbus_link.hpp"

#include <modbus.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cerrno>

#include "common/clock.hpp"

namespace tg::output {

ModbusLink::ModbusLink(ModbusLinkConfig config) : config_(std::move(config)) {}

ModbusLink::~ModbusLink() { stop(); }

void ModbusLink::start() {
  {
    // The start-up fail-safe counts as fresh: the pipeline has not had a chance to be late yet.
    std::lock_guard lock(mutex_);
    command_ns_ = clock::monotonic_ns();
  }
  thread_ = std::thread([this] { run(); });
}

void ModbusLink::stop() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void ModbusLink::set_command(const modbus_map::HostCommand& command, int64_t monotonic_ns) {
  {
    std::lock_guard lock(mutex_);
    // Wake the link only when the content changed; the regular cycle carries repeats.
    modbus_map::HostCommand a = command, b = command_;
    a.heartbeat = b.heartbeat = 0;
    a.sequence = b.sequence = 0;
    changed_ = changed_ || !(a == b);
    command_ = command;
    command_ns_ = monotonic_ns;
  }
  wake_.notify_all();
}

std::optional<ArmSample> ModbusLink::arm() const {
  std::lock_guard lock(mutex_);
  return arm_;
}

LinkStatus ModbusLink::status() const {
  std::lock_guard lock(mutex_);
  return status_;
}

void ModbusLink::run() {
  modbus_t* ctx = modbus_new_tcp(config_.host.c_str(), config_.port);
  if (ctx == nullptr) {
    std::lock_guard lock(mutex_);
    status_.last_error = "cannot create a Modbus context for " + config_.host;
    spdlog::error("modbus: {}", status_.last_error);
    return;
  }
  modbus_set_slave(ctx, config_.unit_id);
  const auto timeout_us = static_cast<uint32_t>(config_.response_timeout_ms) * 1000u;
  modbus_set_response_timeout(ctx, timeout_us / 1000000u, timeout_us % 1000000u);

  bool connected = false;
  int backoff_ms = config_.reconnect_min_ms;
  int64_t next_attempt_ns = 0;
  uint16_t heartbeat = 0;
  uint16_t last_arm_heartbeat = 0;
  bool have_arm_heartbeat = false;
  int64_t arm_heartbeat_changed_ns = 0;
  std::string last_logged_error;

  auto fail = [&](const std::string& what) {
    const std::string msg = what + ": " + modbus_strerror(errno);
    modbus_close(ctx);
    connected = false;
    next_attempt_ns = clock::monotonic_ns() + static_cast<int64_t>(backoff_ms) * clock::kNsPerMs;
    backoff_ms = std::min(backoff_ms * 2, config_.reconnect_max_ms);
    std::lock_guard lock(mutex_);
    ++status_.errors;
    status_.connected = false;
    status_.last_error = msg;
    if (msg != last_logged_error) spdlog::warn("modbus {}:{}: {} (reconnecting)", config_.host, config_.port, msg);
    last_logged_error = msg;
  };

  std::unique_lock lock(mutex_);
  while (!stopping_) {
    lock.unlock();
    const int64_t now = clock::monotonic_ns();
    if (!connected && now >= next_attempt_ns) {
      if (modbus_connect(ctx) == 0) {
        connected = true;
        backoff_ms = config_.reconnect_min_ms;
        spdlog::info("modbus: connected to arm controller {}:{}", config_.host, config_.port);
        last_logged_error.clear();
        std::lock_guard l(mutex_);
        status_.connected = true;
        ++status_.connects;
      } else {
        fail("connect");
      }
    }
    if (connected) {
      modbus_map::HostCommand cmd;
      bool stale = false;
      {
        std::lock_guard l(mutex_);
        cmd = command_;
        changed_ = false;
        stale = now - command_ns_ > static_cast<int64_t>(config_.command_max_age_ms) * clock::kNsPerMs;
      }
      if (stale) {
        // The last command's reasons still hold (a host that stalls while the arm state is stale
        // must not hide that from the controller).
        const uint16_t seq = cmd.sequence;
        cmd = modbus_map::failsafe_command(static_cast<uint16_t>(modbus_map::kReasonPipelineStale | cmd.failsafe_reasons));
        cmd.sequence = seq;
      }
      cmd.heartbeat = ++heartbeat;
      const auto words = modbus_map::encode(cmd);
      if (modbus_write_registers(ctx, modbus_map::kHostBlock, modbus_map::kHostBlockWords, words.data()) !=
          modbus_map::kHostBlockWords) {
        fail("writing the host block");
      } else {
        std::lock_guard l(mutex_);
        ++status_.writes;
        if (cmd.failsafe) ++status_.failsafe_writes;
        if (stale) ++status_.pipeline_stale;
      }
      modbus_map::ArmWords arm_words{};
      if (connected) {
        if (modbus_read_registers(ctx, modbus_map::kArmBlock, modbus_map::kArmBlockWords, arm_words.data()) !=
            modbus_map::kArmBlockWords) {
          fail("reading the arm block");
        } else {
          modbus_map::ArmReport report;
          const int64_t read_ns = clock::monotonic_ns();
          if (auto err = modbus_map::decode(arm_words, report)) {
            std::lock_guard l(mutex_);
            ++status_.errors;
            status_.last_error = "arm block: " + err->message;
            if (status_.last_error != last_logged_error) spdlog::warn("modbus: {}", status_.last_error);
            last_logged_error = status_.last_error;
          } else {
            if (!have_arm_heartbeat || report.heartbeat != last_arm_heartbeat) arm_heartbeat_changed_ns = read_ns;
            have_arm_heartbeat = true;
            last_arm_heartbeat = report.heartbeat;
            std::lock_guard l(mutex_);
            ++status_.reads;
            arm_ = ArmSample{report, read_ns, arm_heartbeat_changed_ns};
          }
        }
      }
    }
    lock.lock();
    const int wait_ms = connected ? config_.cycle_ms
                                  : static_cast<int>(std::clamp<int64_t>(
                                        (next_attempt_ns - clock::monotonic_ns()) / clock::kNsPerMs, 1, config_.cycle_ms));
    wake_.wait_for(lock, std::chrono::milliseconds(wait_ms), [&] { return stopping_ || (connected && changed_); });
  }
  lock.unlock();
  modbus_close(ctx);
  modbus_free(ctx);
}

}  // namespace tg::output
