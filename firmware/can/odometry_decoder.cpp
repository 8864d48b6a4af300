#include "firmware/can/odometry_decoder.hpp"

#include <cmath>

namespace tg::can {

std::optional<uint64_t> extract_raw(const CanFrame& f, const SignalSpec& s) {
  if (s.length_bits < 1 || s.length_bits > 64 || s.start_bit < 0) return std::nullopt;
  uint64_t v = 0;
  if (s.little_endian) {
    if (s.start_bit + s.length_bits > f.len * 8) return std::nullopt;
    for (int i = 0; i < s.length_bits; ++i) {
      const int bit = s.start_bit + i;
      if ((f.data[static_cast<size_t>(bit / 8)] >> (bit % 8)) & 1) v |= uint64_t{1} << i;
    }
  } else {
    // Motorola: start_bit is the MSB in DBC numbering (byte*8 + bit, bit 7 = MSB of the byte); the
    // next bits go down within the byte and on into the following byte's bit 7.
    int bit = s.start_bit;
    for (int i = 0; i < s.length_bits; ++i) {
      const int byte = bit / 8;
      if (byte >= f.len) return std::nullopt;
      v = (v << 1) | ((f.data[static_cast<size_t>(byte)] >> (bit % 8)) & 1);
      bit = (bit % 8 == 0) ? bit + 15 : bit - 1;
    }
  }
  return v;
}

std::optional<double> extract(const CanFrame& f, const SignalSpec& s) {
  const auto raw = extract_raw(f, s);
  if (!raw) return std::nullopt;
  double v;
  if (s.is_signed && s.length_bits < 64 && (*raw >> (s.length_bits - 1)) & 1) {
    v = static_cast<double>(static_cast<int64_t>(*raw) - (int64_t{1} << s.length_bits));
  } else if (s.is_signed && s.length_bits == 64) {
    v = static_cast<double>(static_cast<int64_t>(*raw));
  } else {
    v = static_cast<double>(*raw);
  }
  return v * s.scale + s.offset;
}

OdometryDecoder::OdometryDecoder(OdometryLayout layout, std::string source)
    : layout_(layout), source_(std::move(source)), chainage_m_(layout.start_chainage_m) {}

bool OdometryDecoder::wants(const CanFrame& f) const {
  auto is = [&](const SignalSpec& s) { return s.present && s.id == f.id && s.extended == f.extended; };
  return !f.error && !f.rtr && (is(layout_.pulses) || is(layout_.speed) || is(layout_.direction));
}

void OdometryDecoder::publish(int64_t t) {
  tg::odometry m{};
  m.timestamp_ns = t;
  m.source = source_;
  m.chainage_m = chainage_m_;
  m.speed_m_s = std::abs(speed_m_s_);
  m.direction = m.speed_m_s < layout_.standstill_m_s ? tg::odometry::DIRECTION_STANDSTILL : direction_;
  m.pulse_count = pulse_total_;
  m.valid = valid_;
  latest_ = m;
  ++counters_.samples;
}

bool OdometryDecoder::add(const CanFrame& f) {
  if (!wants(f)) return false;
  ++counters_.frames;
  if (f.timestamp_ns < last_t_ns_) {
    ++counters_.out_of_order;
    counters_.last_problem = "CAN frame older than the previous one";
    return false;
  }
  bool updated = false;
  const auto is = [&](const SignalSpec& s) { return s.present && s.id == f.id && s.extended == f.extended; };
  if (is(layout_.direction)) {
    if (const auto raw = extract_raw(f, layout_.direction)) {
      if (*raw == layout_.direction_forward) direction_ = tg::odometry::DIRECTION_FORWARD;
      else if (*raw == layout_.direction_reverse) direction_ = tg::odometry::DIRECTION_REVERSE;
      else direction_ = tg::odometry::DIRECTION_STANDSTILL;
      updated = true;
    } else {
      ++counters_.implausible;
      counters_.last_problem = "direction frame too short";
    }
  }
  if (is(layout_.speed)) {
    const auto v = extract(f, layout_.speed);
    if (!v || !std::isfinite(*v) || std::abs(*v) > layout_.max_speed_m_s) {
      ++counters_.implausible;
      counters_.last_problem = v ? "speed " + std::to_string(*v) + " m/s is implausible" : "speed frame too short";
      valid_ = false;
    } else {
      // Without a tachometer, integrate speed (trapezoid would need the previous sample; a CAN
      // speed frame every 10-20 ms makes the rectangle rule accurate to millimetres).
      if (!layout_.pulses.present && last_speed_t_ns_ != 0) {
        const double dt = static_cast<double>(f.timestamp_ns - last_speed_t_ns_) * 1e-9;
        if (dt > 0 && dt < 1.0) chainage_m_ += (direction_ == tg::odometry::DIRECTION_REVERSE ? -1 : 1) * std::abs(*v) * dt;
      }
      speed_m_s_ = *v;
      if (layout_.direction.present == false && layout_.speed.is_signed) {
        direction_ = *v > 0 ? tg::odometry::DIRECTION_FORWARD : tg::odometry::DIRECTION_REVERSE;
      }
      last_speed_t_ns_ = f.timestamp_ns;
      valid_ = true;
      updated = true;
    }
  }
  if (is(layout_.pulses)) {
    if (const auto raw = extract_raw(f, layout_.pulses)) {
      if (last_pulses_) {
        const uint64_t modulus_mask = layout_.pulses.length_bits >= 64 ? ~uint64_t{0} : (uint64_t{1} << layout_.pulses.length_bits) - 1;
        const uint64_t delta = (*raw - *last_pulses_) & modulus_mask;
        if (*raw < *last_pulses_) ++counters_.wraps;
        const double dt = std::max(1e-3, static_cast<double>(f.timestamp_ns - last_t_ns_) * 1e-9);
        const double metres = static_cast<double>(delta) / layout_.pulses_per_m;
        if (metres / dt > layout_.max_speed_m_s) {
          ++counters_.implausible;
          counters_.last_problem = "tachometer jumped " + std::to_string(delta) + " pulses";
          valid_ = false;
        } else {
          pulse_total_ += static_cast<int64_t>(delta);
          chainage_m_ += (direction_ == tg::odometry::DIRECTION_REVERSE ? -1 : 1) * metres;
          if (!layout_.speed.present) speed_m_s_ = metres / dt;
          valid_ = true;
        }
      }
      last_pulses_ = *raw;
      updated = true;
    } else {
      ++counters_.implausible;
      counters_.last_problem = "tachometer frame too short";
    }
  }
  last_t_ns_ = f.timestamp_ns;
  if (updated) publish(f.timestamp_ns);
  return updated;
}

}  // namespace tg::can
