// Where CAN frames come from: SocketCAN (raw socket with filters, error frames, bus-off recovery) or
// a candump -L log replayed at its pace. CanOdometrySource turns either into odometry.
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "firmware/can/arm_decoder.hpp"
#include "firmware/can/can_frame.hpp"
#include "firmware/can/odometry_decoder.hpp"
#include "firmware/can/odometry_source.hpp"

namespace tg::can {

struct BusCounters {
  int64_t frames = 0;
  int64_t error_frames = 0;
  int64_t bus_off = 0;
  int64_t restarts = 0;       // bus-off recoveries and reopenings
  int64_t malformed = 0;      // log lines that do not parse
  std::string last_problem;
};

class CanBus {
 public:
  virtual ~CanBus() = default;
  virtual std::optional<CanFrame> read(int timeout_ms) = 0;
  virtual BusCounters counters() const = 0;
  virtual std::string describe() const = 0;
  virtual bool finished() const { return false; }
};

struct SocketCanConfig {
  std::string interface = "can0";
  std::vector<std::pair<uint32_t, bool>> ids;  // (id, extended) to receive; empty: everything
  int reopen_ms = 1000;
};

class SocketCanBus final : public CanBus {
 public:
  // Does not throw: a kernel without CAN (EAFNOSUPPORT) or a missing interface is reported by
  // last_problem and retried every reopen_ms.
  explicit SocketCanBus(SocketCanConfig config);
  ~SocketCanBus() override;
  std::optional<CanFrame> read(int timeout_ms) override;
  BusCounters counters() const override { return counters_; }
  std::string describe() const override { return config_.interface; }
  bool open();  // true when the socket is up; public so tests can see why it is not

 private:
  SocketCanConfig config_;
  int fd_ = -1;
  bool was_open_ = false, in_bus_off_ = false;
  int64_t next_attempt_ns_ = 0;
  BusCounters counters_;
};

struct CandumpConfig {
  std::string file;
  bool recorded_pace = true;
  bool recorded_stamps = true;  // false: frames stamped with the replay time
  bool loop = false;
};

class CandumpReplay final : public CanBus {
 public:
  explicit CandumpReplay(CandumpConfig config);  // throws std::runtime_error for an unreadable file
  std::optional<CanFrame> read(int timeout_ms) override;
  BusCounters counters() const override { return counters_; }
  std::string describe() const override { return config_.file; }
  bool finished() const override { return finished_; }

 private:
  CandumpConfig config_;
  std::vector<std::string> lines_;
  size_t next_ = 0;
  int64_t first_log_ns_ = -1, start_monotonic_ns_ = 0, loop_offset_ns_ = 0, last_log_ns_ = 0;
  bool finished_ = false;
  BusCounters counters_;
};

// The "socketcan" and "candump" odometry drivers: a reader thread feeds the decoders; sample()
// returns each new odometry sample once (nothing until the first frame), arm_sample() each new arm
// state when the layout has one.
class CanOdometrySource final : public OdometrySource {
 public:
  CanOdometrySource(std::string driver, std::unique_ptr<CanBus> bus, OdometryLayout layout, ArmLayout arm = {});
  std::optional<tg::arm_state> arm_sample();
  int64_t arm_implausible() const;
  ~CanOdometrySource() override;
  std::optional<tg::odometry> sample(int64_t now_ns) override;
  std::string driver() const override { return driver_; }
  BusCounters bus_counters() const;
  OdometryCounters decoder_counters() const;
  std::string device() const { return device_; }

 private:
  std::string driver_, device_;
  std::unique_ptr<CanBus> bus_;
  OdometryDecoder decoder_;
  ArmDecoder arm_;
  std::optional<int64_t> last_arm_sent_ns_;
  mutable std::mutex mutex_;
  BusCounters bus_counters_;
  std::atomic<bool> stop_{false};
  std::optional<tg::odometry> last_sent_;
  std::thread thread_;
};

}  // namespace tg::can
