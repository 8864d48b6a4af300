// Vehicle odometry from CAN, per a frame layout given in the configuration (docs/can-odometry.md has
// the layout of the inspection train; the configuration names the id, bits, byte order, scale and
// offset of each signal, as a DBC file would). Signals: wheel tachometer pulse counter (preferred:
// integrates exactly), wheel speed, direction; chainage integrated from the start chainage. Counter
// wrap-around, frames out of time order and implausible jumps are handled and counted. Pure.
#pragma once

#include <tg/odometry.hpp>

#include <cstdint>
#include <optional>
#include <string>

#include "firmware/can/can_frame.hpp"

namespace tg::can {

struct SignalSpec {
  uint32_t id = 0;
  bool extended = false;
  int start_bit = 0;       // little endian (Intel): bit of the LSB, counted from byte 0 bit 0; big endian (Motorola): bit of the MSB in DBC numbering
  int length_bits = 16;
  bool little_endian = true;
  bool is_signed = false;
  double scale = 1.0;      // physical = raw * scale + offset
  double offset = 0.0;
  bool present = false;
};

// The raw bits of a signal, or nullopt when the frame is too short for it.
std::optional<uint64_t> extract_raw(const CanFrame& f, const SignalSpec& s);
std::optional<double> extract(const CanFrame& f, const SignalSpec& s);

struct OdometryLayout {
  SignalSpec pulses;          // tachometer counter, raw counts (wraps at 2^length_bits)
  double pulses_per_m = 100;  // counts per metre of wheel travel
  SignalSpec speed;           // physical unit m/s after scale/offset
  SignalSpec direction;       // raw value compared with the two codes below
  uint64_t direction_forward = 1, direction_reverse = 2;
  double start_chainage_m = 0;
  double standstill_m_s = 0.05;
  double max_speed_m_s = 60;  // faster is implausible: a corrupt or mis-decoded frame
};

struct OdometryCounters {
  int64_t frames = 0;         // frames of the layout's ids
  int64_t samples = 0;        // odometry updates
  int64_t implausible = 0;    // rejected values (speed or pulse jump out of range, short frames)
  int64_t out_of_order = 0;
  int64_t wraps = 0;
  std::string last_problem;
};

class OdometryDecoder {
 public:
  explicit OdometryDecoder(OdometryLayout layout, std::string source = "socketcan");
  // True when the frame updated the odometry.
  bool add(const CanFrame& f);
  std::optional<tg::odometry> latest() const { return latest_; }
  const OdometryCounters& counters() const { return counters_; }
  bool wants(const CanFrame& f) const;

 private:
  void publish(int64_t t_ns);
  OdometryLayout layout_;
  std::string source_;
  OdometryCounters counters_;
  std::optional<tg::odometry> latest_;
  std::optional<uint64_t> last_pulses_;
  int64_t pulse_total_ = 0;
  double chainage_m_;
  double speed_m_s_ = 0;
  int8_t direction_ = tg::odometry::DIRECTION_STANDSTILL;
  int64_t last_t_ns_ = 0, last_speed_t_ns_ = 0;
  bool valid_ = true;
};

}  // namespace tg::can
