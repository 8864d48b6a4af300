// A CAN frame as the head's CAN code sees it, whatever it came from (SocketCAN or a candump log).
#pragma once

#include <array>
#include <cstdint>

namespace tg::can {

struct CanFrame {
  uint32_t id = 0;         // 11 or 29 bits
  bool extended = false;
  bool rtr = false;
  bool error = false;      // an error frame: id carries the CAN_ERR_* class bits
  bool fd = false;
  uint8_t len = 0;         // data bytes, 0-8 (0-64 for CAN FD)
  std::array<uint8_t, 64> data{};
  int64_t timestamp_ns = 0;  // PTP time of reception (kernel stamp, or the log's)
};

// Linux CAN error classes (linux/can/error.h), in the id of an error frame.
inline constexpr uint32_t kErrTxTimeout = 0x001, kErrLostArbitration = 0x002, kErrController = 0x004,
                          kErrProtocol = 0x008, kErrTransceiver = 0x010, kErrNoAck = 0x020, kErrBusOff = 0x040,
                          kErrBusError = 0x080, kErrRestarted = 0x100;

struct ErrorClass {
  bool bus_off = false;
  bool restarted = false;
  bool error_passive = false;  // controller: rx/tx error passive (data[1] bits 0x10 / 0x20)
  bool bus_error = false;
};
inline ErrorClass classify_error(const CanFrame& f) {
  ErrorClass c;
  if (!f.error) return c;
  c.bus_off = (f.id & kErrBusOff) != 0;
  c.restarted = (f.id & kErrRestarted) != 0;
  c.bus_error = (f.id & (kErrBusError | kErrProtocol)) != 0;
  c.error_passive = (f.id & kErrController) != 0 && f.len >= 2 && (f.data[1] & 0x30) != 0;
  return c;
}

}  // namespace tg::can
