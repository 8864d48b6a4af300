// The one way to start a process: logging set up, SIGINT/SIGTERM turned into a stop request, and the
// exit code fixed by what went wrong (0 clean stop, 1 runtime failure, 2 bad configuration or usage).
#pragma once

#include <functional>
#include <string_view>

namespace tg::process {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitConfig = 2;

// Runs body(argc, argv) under the rules above; returns the exit code for main() to return.
int run(std::string_view name, int argc, char** argv, const std::function<int(int, char**)>& body);

// True once SIGINT or SIGTERM arrived.
bool stop_requested();
// Ask the process to stop (as a signal would), e.g. when a bounded run is over.
void request_stop();
// Sleeps up to ms milliseconds, returning early (false) when a stop is requested.
bool sleep_ms(int ms);

// Sets up spdlog: "<time> <process> <level> message" on stderr. level: trace, debug, info, warn, error.
void setup_logging(std::string_view name, std::string_view level = "info");

}  // namespace tg::process
