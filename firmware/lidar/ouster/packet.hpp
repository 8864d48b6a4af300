// Ouster lidar packet layout, read per the sensor metadata: the packet header (eUDP profiles), one
// header per measurement column, and the pixels of each column. Pure: bytes in, views out.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>

#include "firmware/lidar/ouster/metadata.hpp"

namespace tg::lidar::ouster {

enum class PacketError : uint8_t {
  kNone,
  kWrongSize,        // the datagram is not the size the metadata gives for its profile: wrong metadata, truncated or oversized
  kBadPacketType,    // eUDP packet_type is not 1 (lidar data)
};

inline constexpr int kMaxColumnsPerPacket = 64;

struct ColumnView {
  uint64_t timestamp_ns = 0;   // sensor clock (see metadata timestamp_mode)
  uint16_t measurement_id = 0; // column index within the frame, 0 .. columns_per_frame-1
  uint16_t frame_id = 0;       // legacy only: the column's frame; eUDP: the packet's
  bool valid = false;          // column status: the sensor measured this column
  size_t offset = 0;           // byte offset of the column in the packet
};

struct PacketView {
  uint16_t frame_id = 0;
  uint32_t initialization_id = 0;  // eUDP only (0 for legacy)
  uint64_t serial = 0;             // eUDP only
  int column_count = 0;
  std::array<ColumnView, kMaxColumnsPerPacket> columns{};
};

struct Pixel {
  uint32_t range_mm = 0;      // 0: no return
  uint16_t reflectivity = 0;
  uint32_t range2_mm = 0;     // second return (dual profile), 0 otherwise
  uint16_t reflectivity2 = 0;
};

// Parses the packet and column headers. packet.size() must be exactly the metadata's packet size.
PacketError parse_packet(const Metadata& meta, std::span<const uint8_t> packet, PacketView& out);
// Reads one pixel of a column that parse_packet returned.
Pixel read_pixel(const Metadata& meta, std::span<const uint8_t> packet, const ColumnView& column, int beam);

std::string describe(PacketError e, const Metadata& meta, size_t bytes);

}  // namespace tg::lidar::ouster
