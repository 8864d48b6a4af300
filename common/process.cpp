#include "common/process.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <exception>
#include <string>
#include <thread>

#include "common/config.hpp"

namespace tg::process {
namespace {

std::atomic<bool> g_stop{false};

void on_signal(int) { g_stop.store(true); }

void install_signal_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  // A vanished TCP peer must be an error return, not a process kill.
  std::signal(SIGPIPE, SIG_IGN);
}

}  // namespace

bool stop_requested() { return g_stop.load(std::memory_order_relaxed); }
void request_stop() { g_stop.store(true); }

bool sleep_ms(int ms) {
  for (int slept = 0; slept < ms; slept += 10) {
    if (stop_requested()) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(std::min(10, ms - slept)));
  }
  return !stop_requested();
}

void setup_logging(std::string_view name, std::string_view level) {
  auto logger = spdlog::stderr_color_mt(std::string(name));
  logger->set_pattern("%H:%M:%S.%e %n %^%l%$ %v");
  logger->set_level(spdlog::level::from_str(std::string(level)));
  spdlog::set_default_logger(logger);
}

int run(std::string_view name, int argc, char** argv, const std::function<int(int, char**)>& body) {
  install_signal_handlers();
  if (!spdlog::get(std::string(name))) setup_logging(name);
  try {
    return body(argc, argv);
  } catch (const config::Error& e) {
    spdlog::error("configuration error: {}", e.what());
    return kExitConfig;
  } catch (const std::exception& e) {
    spdlog::critical("stopped by an error: {}", e.what());
    return kExitFailure;
  }
}

}  // namespace tg::process
