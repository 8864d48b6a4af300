#include "firmware/can/arm_decoder.hpp"

#include <cmath>

namespace tg::can {
namespace {

bool matches(const SignalSpec& s, const CanFrame& f) { return s.present && s.id == f.id && s.extended == f.extended; }

}  // namespace

bool ArmDecoder::wants(const CanFrame& f) const {
  if (f.error || f.rtr || !layout_.present) return false;
  for (const auto& s : layout_.retraction_mm)
    if (matches(s, f)) return true;
  return matches(layout_.controller_state, f) || matches(layout_.heartbeat, f);
}

bool ArmDecoder::add(const CanFrame& f) {
  if (!wants(f)) return false;
  bool updated = false;
  for (size_t a = 0; a < layout_.retraction_mm.size(); ++a) {
    if (!matches(layout_.retraction_mm[a], f)) continue;
    const auto v = extract(f, layout_.retraction_mm[a]);
    if (!v || !std::isfinite(*v) || std::abs(*v) > layout_.max_retraction_mm) {
      ++implausible_;
      continue;
    }
    state_.retraction_mm[a] = static_cast<int32_t>(std::lround(*v));
    updated = true;
  }
  if (matches(layout_.controller_state, f)) {
    if (const auto raw = extract_raw(f, layout_.controller_state)) {
      state_.controller_state = *raw <= 4 ? static_cast<int8_t>(*raw) : tg::arm_state::CONTROLLER_UNKNOWN;
      updated = true;
    } else {
      ++implausible_;
    }
  }
  if (matches(layout_.heartbeat, f)) {
    if (const auto raw = extract_raw(f, layout_.heartbeat)) {
      state_.controller_heartbeat = static_cast<int32_t>(*raw & 0x7fffffff);
      updated = true;
    } else {
      ++implausible_;
    }
  }
  if (updated) {
    state_.timestamp_ns = f.timestamp_ns;
    state_.link_ok = true;
    latest_ = state_;
  }
  return updated;
}

}  // namespace tg::can
