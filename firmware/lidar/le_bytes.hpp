// Little-endian field access for the wire formats of the drivers (Ouster, Livox, pcap, GigE). Every
// read is bounds-checked by the caller's span; these helpers assemble bytes explicitly so that the
// decoders do not depend on the host's byte order or on alignment.
#pragma once

#include <cstdint>
#include <cstring>
#include <span>

namespace tg::wire {

inline uint8_t u8(std::span<const uint8_t> b, size_t at) { return b[at]; }
inline uint16_t u16le(std::span<const uint8_t> b, size_t at) {
  return static_cast<uint16_t>(b[at] | (b[at + 1] << 8));
}
inline uint32_t u32le(std::span<const uint8_t> b, size_t at) {
  return static_cast<uint32_t>(b[at]) | (static_cast<uint32_t>(b[at + 1]) << 8) |
         (static_cast<uint32_t>(b[at + 2]) << 16) | (static_cast<uint32_t>(b[at + 3]) << 24);
}
inline uint64_t u64le(std::span<const uint8_t> b, size_t at) {
  return static_cast<uint64_t>(u32le(b, at)) | (static_cast<uint64_t>(u32le(b, at + 4)) << 32);
}
inline int16_t i16le(std::span<const uint8_t> b, size_t at) { return static_cast<int16_t>(u16le(b, at)); }
inline int32_t i32le(std::span<const uint8_t> b, size_t at) { return static_cast<int32_t>(u32le(b, at)); }
inline float f32le(std::span<const uint8_t> b, size_t at) {
  const uint32_t bits = u32le(b, at);
  float f;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}
inline uint16_t u16be(std::span<const uint8_t> b, size_t at) {
  return static_cast<uint16_t>((b[at] << 8) | b[at + 1]);
}
inline uint32_t u32be(std::span<const uint8_t> b, size_t at) {
  return (static_cast<uint32_t>(b[at]) << 24) | (static_cast<uint32_t>(b[at + 1]) << 16) |
         (static_cast<uint32_t>(b[at + 2]) << 8) | static_cast<uint32_t>(b[at + 3]);
}

// Writers, for emulators and tests.
inline void put_u16le(uint8_t* p, uint16_t v) {
  p[0] = static_cast<uint8_t>(v);
  p[1] = static_cast<uint8_t>(v >> 8);
}
inline void put_u32le(uint8_t* p, uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<uint8_t>(v >> (8 * i));
}
inline void put_u64le(uint8_t* p, uint64_t v) {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<uint8_t>(v >> (8 * i));
}
inline void put_i32le(uint8_t* p, int32_t v) { put_u32le(p, static_cast<uint32_t>(v)); }
inline void put_f32le(uint8_t* p, float f) {
  uint32_t bits;
  std::memcpy(&bits, &f, sizeof bits);
  put_u32le(p, bits);
}

}  // namespace tg::wire
