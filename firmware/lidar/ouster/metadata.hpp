// Ouster sensor metadata (the JSON a sensor serves at /api/v1/sensor/metadata and that ouster-sdk
// stores beside every capture): what is needed to decode its lidar packets into points. Both layouts
// are read: the flat one of firmware 2.0-2.3 (data_format, beam_altitude_angles at the top) and the
// nested one of later firmware (beam_intrinsics, lidar_intrinsics, lidar_data_format, config_params,
// sensor_info). Keys a file leaves out take the sensor's documented defaults (LEGACY profile, 16
// columns per packet, one pixel per beam, the full column window).
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace tg::lidar::ouster {

enum class Profile : uint8_t {
  kLegacy,             // fw < 2.0 and LEGACY: 16 B column header, 12 B pixels, 4 B column footer
  kRng19Rfl8Sig16Nir16,      // single return, 12 B pixels
  kRng19Rfl8Sig16Nir16Dual,  // dual return, 16 B pixels
  kRng15Rfl8Nir8,      // low data rate: 4 B pixels, range in units of 8 mm
};

std::string_view profile_name(Profile p);

// The metadata does not describe the packets it is used with, or is not Ouster metadata at all.
class MetadataError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Metadata {
  std::string prod_line;          // e.g. "OS-1-128"
  std::string serial;             // prod_sn, "" when absent
  uint32_t initialization_id = 0; // 0: not in the file (legacy); eUDP packets carry it, so a mismatch is seen
  std::string firmware;           // build_rev
  std::string lidar_mode;         // e.g. "1024x10"
  double frame_rate_hz = 10;      // from lidar_mode
  std::string timestamp_mode;     // e.g. "TIME_FROM_INTERNAL_OSC", "TIME_FROM_PTP_1588"; "" when absent

  Profile profile = Profile::kLegacy;
  int pixels_per_column = 0;      // beams
  int columns_per_packet = 16;
  int columns_per_frame = 1024;
  int column_first = 0;           // column window, inclusive; first > last wraps around
  int column_last = 1023;

  std::vector<double> beam_altitude_deg;  // per beam
  std::vector<double> beam_azimuth_deg;   // per beam
  Eigen::Matrix4d beam_to_lidar = Eigen::Matrix4d::Identity();      // mm
  Eigen::Matrix4d lidar_to_sensor = Eigen::Matrix4d::Identity();    // mm

  int udp_port_lidar = 7502;
  int udp_port_imu = 7503;

  // Wire layout for this profile and size.
  int packet_header_bytes() const;
  int column_header_bytes() const;
  int pixel_bytes() const;
  int column_footer_bytes() const;
  int packet_footer_bytes() const;
  int column_bytes() const;
  int lidar_packet_bytes() const;
  // Columns of one frame (the column window), and packets that carry them.
  int columns_in_window() const;
  int packets_per_frame() const;
  bool in_window(int measurement_id) const;
};

// Throws MetadataError naming the key and what was wrong.
Metadata parse_metadata(std::string_view json_text);
Metadata load_metadata(const std::string& path);

}  // namespace tg::lidar::ouster
