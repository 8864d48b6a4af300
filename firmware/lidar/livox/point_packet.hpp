// Livox SDK v1 point-data datagrams (LivoxEthPacket in livox_def.h): an 18-byte header
//   version u8 (5) | slot u8 | lidar id u8 | reserved u8 | status code u32 | timestamp type u8 |
//   data type u8 | timestamp 8 B
// and a whole number of points of the data type (Cartesian, spherical, extended with tag, dual and
// triple returns) or one IMU sample. Pure.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace tg::lidar::livox {

enum class DataType : uint8_t {
  kCartesian = 0, kSpherical = 1, kExtCartesian = 2, kExtSpherical = 3, kDualExtCartesian = 4,
  kDualExtSpherical = 5, kImu = 6, kTripleExtCartesian = 7, kTripleExtSpherical = 8,
};
enum class TimestampType : uint8_t { kNone = 0, kPtp = 1, kReserved = 2, kPpsGps = 3, kPps = 4 };

inline constexpr uint8_t kPointPacketVersion = 5;
inline constexpr size_t kPointHeaderBytes = 18;

struct PointPacketHeader {
  uint8_t version = 0, slot = 0, lidar_id = 0;
  uint32_t status_code = 0;
  TimestampType timestamp_type = TimestampType::kNone;
  DataType data_type = DataType::kExtCartesian;
  uint8_t timestamp[8] = {};
};

struct RawPoint {
  float x_m = 0, y_m = 0, z_m = 0;
  uint8_t reflectivity = 0;
  uint8_t tag = 0;           // extended formats: bits 0-1 spatial noise confidence, 2-3 intensity noise confidence, 4-5 return
  uint8_t return_index = 0;  // 0 first, 1 second, 2 third (multi-return formats)
  uint16_t group = 0;        // index of the point's firing within the packet: its time is timestamp + group * interval
};

struct ImuSample {
  float gyro_rad_s[3] = {0, 0, 0};
  float accel_g[3] = {0, 0, 0};
};

enum class PointPacketError : uint8_t { kNone, kShort, kUnknownVersion, kUnknownDataType, kBadLength, kBadTimestamp };
const char* describe(PointPacketError e);

// Bytes of one firing (all its returns) and firings per full packet, per data type (0 if unknown).
size_t group_bytes(DataType t);
int groups_per_packet(DataType t);
int returns_per_group(DataType t);

// Parses the header and the points (or the IMU sample). No-return points (all coordinates 0) are kept:
// the caller decides. points is cleared first.
PointPacketError parse_point_packet(std::span<const uint8_t> packet, PointPacketHeader& header,
                                    std::vector<RawPoint>& points, ImuSample* imu);
// The packet's time stamp in ns: since device boot (none), PTP ns (ptp), UTC ns since the epoch
// (pps_gps, from its year/month/day/hour + microseconds), ns since the last PPS-aligned count (pps).
// Returns false for an impossible date.
bool timestamp_ns(const PointPacketHeader& header, int64_t& ns);

// Tag noise classes (2-bit confidence: 0 not noise, 1 high, 2 moderate, 3 low).
inline int spatial_noise(uint8_t tag) { return tag & 0x3; }
inline int intensity_noise(uint8_t tag) { return (tag >> 2) & 0x3; }

// Builders for the emulator and tests.
std::vector<uint8_t> encode_point_packet(const PointPacketHeader& header, std::span<const RawPoint> points);
std::vector<uint8_t> encode_imu_packet(const PointPacketHeader& header, const ImuSample& imu);
void set_timestamp_ns(PointPacketHeader& header, int64_t ns);  // none, ptp, pps
void set_timestamp_utc(PointPacketHeader& header, int64_t utc_ns);  // pps_gps

}  // namespace tg::lidar::livox
