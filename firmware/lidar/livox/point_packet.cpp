#include "firmware/lidar/livox/point_packet.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <ctime>

#include "firmware/lidar/le_bytes.hpp"

namespace tg::lidar::livox {
namespace {

using namespace tg::wire;

// Days since 1970-01-01 of a civil date (Howard Hinnant's algorithm, public domain).
int64_t days_from_civil(int64_t y, unsigned m, unsigned d) {
  y -= m <= 2;
  const int64_t era = (y >= 0 ? y : y - 399) / 400;
  const auto yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m > 2 ? m - 3 : m + 9) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<int64_t>(doe) - 719468;
}

}  // namespace

const char* describe(PointPacketError e) {
  switch (e) {
    case PointPacketError::kNone: return "ok";
    case PointPacketError::kShort: return "shorter than the 18-byte point header";
    case PointPacketError::kUnknownVersion: return "unknown point packet version";
    case PointPacketError::kUnknownDataType: return "unknown point data type";
    case PointPacketError::kBadLength: return "not a whole number of points of its data type, or too many";
    case PointPacketError::kBadTimestamp: return "impossible time stamp";
  }
  return "?";
}

size_t group_bytes(DataType t) {
  switch (t) {
    case DataType::kCartesian: return 13;
    case DataType::kSpherical: return 9;
    case DataType::kExtCartesian: return 14;
    case DataType::kExtSpherical: return 10;
    case DataType::kDualExtCartesian: return 28;
    case DataType::kDualExtSpherical: return 16;
    case DataType::kImu: return 24;
    case DataType::kTripleExtCartesian: return 42;
    case DataType::kTripleExtSpherical: return 22;
  }
  return 0;
}

int groups_per_packet(DataType t) {
  switch (t) {
    case DataType::kCartesian: case DataType::kSpherical: return 100;
    case DataType::kExtCartesian: case DataType::kExtSpherical: return 96;
    case DataType::kDualExtCartesian: case DataType::kDualExtSpherical: return 48;
    case DataType::kImu: return 1;
    case DataType::kTripleExtCartesian: case DataType::kTripleExtSpherical: return 30;
  }
  return 0;
}

int returns_per_group(DataType t) {
  switch (t) {
    case DataType::kDualExtCartesian: case DataType::kDualExtSpherical: return 2;
    case DataType::kTripleExtCartesian: case DataType::kTripleExtSpherical: return 3;
    case DataType::kImu: return 0;
    default: return 1;
  }
}

PointPacketError parse_point_packet(std::span<const uint8_t> b, PointPacketHeader& h, std::vector<RawPoint>& points,
                                    ImuSample* imu) {
  points.clear();
  if (b.size() < kPointHeaderBytes) return PointPacketError::kShort;
  h.version = b[0];
  h.slot = b[1];
  h.lidar_id = b[2];
  h.status_code = u32le(b, 4);
  h.timestamp_type = static_cast<TimestampType>(b[8]);
  h.data_type = static_cast<DataType>(b[9]);
  for (int i = 0; i < 8; ++i) h.timestamp[i] = b[10 + static_cast<size_t>(i)];
  if (h.version != kPointPacketVersion) return PointPacketError::kUnknownVersion;
  const size_t gb = group_bytes(h.data_type);
  if (gb == 0 || b[9] > 8) return PointPacketError::kUnknownDataType;
  if (b[8] > 4) return PointPacketError::kBadTimestamp;
  const auto body = b.subspan(kPointHeaderBytes);
  if (body.empty() || body.size() % gb != 0 || body.size() / gb > static_cast<size_t>(groups_per_packet(h.data_type))) {
    return PointPacketError::kBadLength;
  }
  const size_t groups = body.size() / gb;
  if (h.data_type == DataType::kImu) {
    if (imu != nullptr) {
      for (int i = 0; i < 3; ++i) imu->gyro_rad_s[i] = f32le(body, 4 * static_cast<size_t>(i));
      for (int i = 0; i < 3; ++i) imu->accel_g[i] = f32le(body, 12 + 4 * static_cast<size_t>(i));
    }
    return PointPacketError::kNone;
  }
  const int returns = returns_per_group(h.data_type);
  points.reserve(groups * static_cast<size_t>(returns));
  for (size_t g = 0; g < groups; ++g) {
    const size_t at = g * gb;
    auto push = [&](float x, float y, float z, uint8_t refl, uint8_t tag, int ret) {
      points.push_back({x, y, z, refl, tag, static_cast<uint8_t>(ret), static_cast<uint16_t>(g)});
    };
    auto spherical = [&](uint32_t depth_mm, uint16_t theta_cdeg, uint16_t phi_cdeg, uint8_t refl, uint8_t tag, int ret) {
      // theta: zenith angle, phi: azimuth, both in 0.01 degree.
      const double th = theta_cdeg * 0.01 * M_PI / 180.0, ph = phi_cdeg * 0.01 * M_PI / 180.0, d = depth_mm * 0.001;
      push(static_cast<float>(d * std::sin(th) * std::cos(ph)), static_cast<float>(d * std::sin(th) * std::sin(ph)),
           static_cast<float>(d * std::cos(th)), refl, tag, ret);
    };
    switch (h.data_type) {
      case DataType::kCartesian:
        push(i32le(body, at) * 1e-3f, i32le(body, at + 4) * 1e-3f, i32le(body, at + 8) * 1e-3f, body[at + 12], 0, 0);
        break;
      case DataType::kSpherical:
        spherical(u32le(body, at), u16le(body, at + 4), u16le(body, at + 6), body[at + 8], 0, 0);
        break;
      case DataType::kExtCartesian: case DataType::kDualExtCartesian: case DataType::kTripleExtCartesian:
        for (int r = 0; r < returns; ++r) {
          const size_t o = at + 14 * static_cast<size_t>(r);
          push(i32le(body, o) * 1e-3f, i32le(body, o + 4) * 1e-3f, i32le(body, o + 8) * 1e-3f, body[o + 12], body[o + 13], r);
        }
        break;
      case DataType::kExtSpherical:
        spherical(u32le(body, at), u16le(body, at + 4), u16le(body, at + 6), body[at + 8], body[at + 9], 0);
        break;
      case DataType::kDualExtSpherical: case DataType::kTripleExtSpherical:
        // theta, phi shared by the returns, then depth u32 + reflectivity + tag per return.
        for (int r = 0; r < returns; ++r) {
          const size_t o = at + 4 + 6 * static_cast<size_t>(r);
          spherical(u32le(body, o), u16le(body, at), u16le(body, at + 2), body[o + 4], body[o + 5], r);
        }
        break;
      case DataType::kImu: break;
    }
  }
  return PointPacketError::kNone;
}

bool timestamp_ns(const PointPacketHeader& h, int64_t& ns) {
  const std::span<const uint8_t> t(h.timestamp, 8);
  if (h.timestamp_type == TimestampType::kPpsGps) {
    // UTC: year since 2000, month, day, hour, then microseconds within the hour (u32).
    const unsigned year = 2000 + t[0], month = t[1], day = t[2], hour = t[3];
    const uint32_t us = u32le(t, 4);
    if (month < 1 || month > 12 || day < 1 || day > 31 || hour > 23 || us >= 3'600'000'000U) return false;
    ns = (days_from_civil(year, month, day) * 86400 + static_cast<int64_t>(hour) * 3600) * 1'000'000'000 +
         static_cast<int64_t>(us) * 1000;
    return true;
  }
  const uint64_t v = u64le(t, 0);
  if (v > static_cast<uint64_t>(INT64_MAX)) return false;
  ns = static_cast<int64_t>(v);
  return true;
}

void set_timestamp_ns(PointPacketHeader& h, int64_t ns) {
  put_u64le(h.timestamp, static_cast<uint64_t>(ns));
}

void set_timestamp_utc(PointPacketHeader& h, int64_t utc_ns) {
  const time_t secs = static_cast<time_t>(utc_ns / 1'000'000'000);
  tm u{};
  gmtime_r(&secs, &u);
  h.timestamp[0] = static_cast<uint8_t>(u.tm_year + 1900 - 2000);
  h.timestamp[1] = static_cast<uint8_t>(u.tm_mon + 1);
  h.timestamp[2] = static_cast<uint8_t>(u.tm_mday);
  h.timestamp[3] = static_cast<uint8_t>(u.tm_hour);
  const int64_t us = (static_cast<int64_t>(u.tm_min) * 60 + u.tm_sec) * 1'000'000 + (utc_ns % 1'000'000'000) / 1000;
  put_u32le(h.timestamp + 4, static_cast<uint32_t>(us));
}

namespace {
std::vector<uint8_t> header_bytes(const PointPacketHeader& h, size_t body) {
  // Built in a fixed array (GCC 12 cannot see that a vector's data() is not null here).
  std::array<uint8_t, kPointHeaderBytes> o{};
  o[0] = h.version;
  o[1] = h.slot;
  o[2] = h.lidar_id;
  put_u32le(o.data() + 4, h.status_code);
  o[8] = static_cast<uint8_t>(h.timestamp_type);
  o[9] = static_cast<uint8_t>(h.data_type);
  std::copy(h.timestamp, h.timestamp + 8, o.begin() + 10);
  std::vector<uint8_t> out(o.begin(), o.end());
  out.resize(kPointHeaderBytes + body, 0);
  return out;
}
int32_t mm(float m) { return static_cast<int32_t>(std::lround(m * 1000.0f)); }
}  // namespace

std::vector<uint8_t> encode_point_packet(const PointPacketHeader& h, std::span<const RawPoint> points) {
  const int returns = returns_per_group(h.data_type);
  const size_t groups = returns > 0 ? points.size() / static_cast<size_t>(returns) : 0;
  const size_t gb = group_bytes(h.data_type);
  auto out = header_bytes(h, groups * gb);
  uint8_t* body = out.data() + kPointHeaderBytes;
  for (size_t g = 0; g < groups; ++g) {
    for (int r = 0; r < returns; ++r) {
      const RawPoint& p = points[g * static_cast<size_t>(returns) + static_cast<size_t>(r)];
      uint8_t* o = body + g * gb;
      if (h.data_type == DataType::kCartesian) {
        put_i32le(o, mm(p.x_m)); put_i32le(o + 4, mm(p.y_m)); put_i32le(o + 8, mm(p.z_m));
        o[12] = p.reflectivity;
      } else {  // extended Cartesian, dual, triple (the emulator's formats)
        o += 14 * static_cast<size_t>(r);
        put_i32le(o, mm(p.x_m)); put_i32le(o + 4, mm(p.y_m)); put_i32le(o + 8, mm(p.z_m));
        o[12] = p.reflectivity;
        o[13] = p.tag;
      }
    }
  }
  return out;
}

std::vector<uint8_t> encode_imu_packet(const PointPacketHeader& h, const ImuSample& imu) {
  auto out = header_bytes(h, 24);
  for (int i = 0; i < 3; ++i) put_f32le(&out[kPointHeaderBytes + 4 * static_cast<size_t>(i)], imu.gyro_rad_s[i]);
  for (int i = 0; i < 3; ++i) put_f32le(&out[kPointHeaderBytes + 12 + 4 * static_cast<size_t>(i)], imu.accel_g[i]);
  return out;
}

}  // namespace tg::lidar::livox
