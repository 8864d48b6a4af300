// Which Modbus requests the arm controller accepts, per the register map: the exception code a
// request gets, or 0. Pure, so that every error path is unit-tested without a socket.
#pragma once

#include <cstdint>
#include <span>

namespace tg::armsim {

inline constexpr int kFnReadHolding = 0x03;
inline constexpr int kFnWriteSingle = 0x06;
inline constexpr int kFnWriteMultiple = 0x10;

inline constexpr int kExIllegalFunction = 0x01;
inline constexpr int kExIllegalDataAddress = 0x02;
inline constexpr int kExIllegalDataValue = 0x03;

// function: Modbus function code; address, count: first register and number of registers;
// values: the registers a write carries (empty for reads).
int check_request(int function, uint16_t address, uint16_t count, std::span<const uint16_t> values);

}  // namespace tg::armsim
