#include "host/tools/arm_sim/register_access.hpp"

#include "proto/modbus_map.hpp"

namespace tg::armsim {

int check_request(int function, uint16_t address, uint16_t count, std::span<const uint16_t> values) {
  using namespace modbus_map;
  if (function != kFnReadHolding && function != kFnWriteSingle && function != kFnWriteMultiple) return kExIllegalFunction;
  if (count == 0 || count > 125) return kExIllegalDataValue;  // the protocol's own limit for 0x03 / 0x10
  const uint32_t end = static_cast<uint32_t>(address) + count;
  for (uint32_t a = address; a < end; ++a) {
    const Register* r = covering(static_cast<uint16_t>(a));
    if (r == nullptr) return kExIllegalDataAddress;
    if (function == kFnReadHolding) continue;
    // Writes: only the host's registers, and 32-bit values whole.
    if (r->access != Access::kHostWrites) return kExIllegalDataAddress;
    if (r->address < address || static_cast<uint32_t>(r->address + words(r->type)) > end) return kExIllegalDataAddress;
  }
  if (function == kFnReadHolding) return 0;
  if (values.size() != count) return kExIllegalDataValue;
  if (check_value(address, values)) return kExIllegalDataValue;
  return 0;
}

}  // namespace tg::armsim
