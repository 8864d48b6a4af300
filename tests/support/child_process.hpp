// A child process for integration tests: started with posix_spawn, its stdout and stderr captured to
// files, stopped with SIGTERM (or killed) and always reaped, so that a failing test leaves no orphan.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace tg::test {

class ChildProcess {
 public:
  // Starts argv[0] with the arguments; output goes to <log_prefix>.out / .err.
  ChildProcess(std::vector<std::string> argv, const std::string& log_prefix);
  ~ChildProcess();  // SIGTERM, then SIGKILL after 3 s, and reap
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  bool running();
  void signal(int sig);
  // Sends SIGTERM and waits up to timeout; returns the exit code (or 128+signal), nullopt on timeout.
  std::optional<int> stop(std::chrono::milliseconds timeout = std::chrono::milliseconds(5000));
  // Waits for the process to exit by itself.
  std::optional<int> wait(std::chrono::milliseconds timeout);
  std::string out() const;  // captured stdout so far
  std::string err() const;  // captured stderr so far
  const std::string& name() const { return name_; }

 private:
  pid_t pid_ = -1;
  std::optional<int> status_;
  std::string name_, out_path_, err_path_;
};

// Polls pred every 10 ms until it is true or timeout passes; returns its last value.
template <class Pred>
bool wait_until(Pred pred, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    struct timespec ts {0, 10'000'000};
    nanosleep(&ts, nullptr);
  }
  return pred();
}

std::string read_file(const std::string& path);

}  // namespace tg::test
