#include "firmware/lidar/ouster/packet.hpp"

#include "firmware/lidar/le_bytes.hpp"

namespace tg::lidar::ouster {

using namespace tg::wire;

PacketError parse_packet(const Metadata& meta, std::span<const uint8_t> packet, PacketView& out) {
  if (packet.size() != static_cast<size_t>(meta.lidar_packet_bytes()) || meta.columns_per_packet > kMaxColumnsPerPacket) {
    return PacketError::kWrongSize;
  }
  const bool legacy = meta.profile == Profile::kLegacy;
  if (!legacy) {
    if (u16le(packet, 0) != 1) return PacketError::kBadPacketType;
    out.frame_id = u16le(packet, 2);
    out.initialization_id = u32le(packet, 4) & 0xffffff;
    out.serial = u64le(packet, 7) & 0xffffffffffULL;
  } else {
    out.initialization_id = 0;
    out.serial = 0;
  }
  const size_t col_bytes = static_cast<size_t>(meta.column_bytes());
  out.column_count = meta.columns_per_packet;
  for (int c = 0; c < meta.columns_per_packet; ++c) {
    ColumnView& col = out.columns[static_cast<size_t>(c)];
    col.offset = static_cast<size_t>(meta.packet_header_bytes()) + static_cast<size_t>(c) * col_bytes;
    col.timestamp_ns = u64le(packet, col.offset);
    col.measurement_id = u16le(packet, col.offset + 8);
    if (legacy) {
      col.frame_id = u16le(packet, col.offset + 10);
      // Legacy status: a 32-bit footer, all ones when the column is valid.
      col.valid = u32le(packet, col.offset + col_bytes - 4) == 0xffffffffU;
    } else {
      col.frame_id = out.frame_id;
      col.valid = (u16le(packet, col.offset + 10) & 0x1) != 0;
    }
  }
  if (legacy) out.frame_id = out.columns[0].frame_id;
  return PacketError::kNone;
}

Pixel read_pixel(const Metadata& meta, std::span<const uint8_t> packet, const ColumnView& column, int beam) {
  const size_t at = column.offset + static_cast<size_t>(meta.column_header_bytes()) +
                    static_cast<size_t>(beam) * static_cast<size_t>(meta.pixel_bytes());
  Pixel p;
  switch (meta.profile) {
    case Profile::kLegacy:
      p.range_mm = u32le(packet, at) & 0x000fffff;
      p.reflectivity = u16le(packet, at + 4);
      break;
    case Profile::kRng19Rfl8Sig16Nir16:
      p.range_mm = u32le(packet, at) & 0x0007ffff;
      p.reflectivity = u8(packet, at + 4);
      break;
    case Profile::kRng19Rfl8Sig16Nir16Dual:
      p.range_mm = u32le(packet, at) & 0x0007ffff;
      p.reflectivity = u8(packet, at + 3);
      p.range2_mm = u32le(packet, at + 4) & 0x0007ffff;
      p.reflectivity2 = u8(packet, at + 7);
      break;
    case Profile::kRng15Rfl8Nir8:
      p.range_mm = static_cast<uint32_t>(u16le(packet, at) & 0x7fff) << 3;  // units of 8 mm
      p.reflectivity = u8(packet, at + 2);
      break;
  }
  return p;
}

std::string describe(PacketError e, const Metadata& meta, size_t bytes) {
  switch (e) {
    case PacketError::kNone: return "";
    case PacketError::kWrongSize:
      return "lidar packet of " + std::to_string(bytes) + " B, but the metadata (" + std::string(profile_name(meta.profile)) +
             ", " + std::to_string(meta.pixels_per_column) + " px, " + std::to_string(meta.columns_per_packet) +
             " columns) gives " + std::to_string(meta.lidar_packet_bytes()) + " B";
    case PacketError::kBadPacketType: return "eUDP packet type is not 1 (lidar data)";
  }
  return "?";
}

}  // namespace tg::lidar::ouster
