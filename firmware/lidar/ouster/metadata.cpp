#include "firmware/lidar/ouster/metadata.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <sstream>

namespace tg::lidar::ouster {
namespace {

using nlohmann::json;

// The first of the given paths that the document has, or null.
const json* find(const json& doc, std::initializer_list<std::initializer_list<const char*>> paths) {
  for (const auto& path : paths) {
    const json* node = &doc;
    for (const char* key : path) {
      if (!node->is_object() || !node->contains(key)) {
        node = nullptr;
        break;
      }
      node = &(*node)[key];
    }
    if (node != nullptr && !node->is_null()) return node;
  }
  return nullptr;
}

std::vector<double> number_list(const json* node, const char* key, size_t expected_count) {
  if (node == nullptr) throw MetadataError(std::string("metadata: '") + key + "' missing");
  if (!node->is_array()) throw MetadataError(std::string("metadata: '") + key + "' is not a list");
  std::vector<double> out;
  for (const auto& v : *node) {
    if (!v.is_number()) throw MetadataError(std::string("metadata: '") + key + "' holds a non-number");
    const double d = v.get<double>();
    if (!std::isfinite(d)) throw MetadataError(std::string("metadata: '") + key + "' holds a non-finite number");
    out.push_back(d);
  }
  if (expected_count != 0 && out.size() != expected_count) {
    throw MetadataError(std::string("metadata: '") + key + "' has " + std::to_string(out.size()) +
                        " values, expected " + std::to_string(expected_count));
  }
  return out;
}

Eigen::Matrix4d matrix(const json* node, const char* key, const Eigen::Matrix4d& fallback) {
  if (node == nullptr) return fallback;
  const auto v = number_list(node, key, 16);
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = v[static_cast<size_t>(r * 4 + c)];
  return m;
}

int integer(const json* node, const char* key, int fallback, int min, int max) {
  if (node == nullptr) return fallback;
  if (node->is_string() && node->get<std::string>().empty()) return fallback;  // older files write "" for unset
  if (!node->is_number_integer()) throw MetadataError(std::string("metadata: '") + key + "' is not an integer");
  const int64_t v = node->get<int64_t>();
  if (v < min || v > max) {
    throw MetadataError(std::string("metadata: '") + key + "' = " + std::to_string(v) + " is outside " +
                        std::to_string(min) + ".." + std::to_string(max));
  }
  return static_cast<int>(v);
}

std::string text(const json* node) {
  if (node == nullptr) return {};
  if (node->is_string()) return node->get<std::string>();
  if (node->is_number_integer()) return std::to_string(node->get<int64_t>());
  return {};
}

// Defaults documented per product line (ouster-sdk's metadata defaults), for files that predate the key.
double default_beam_origin_mm(const std::string& prod_line) {
  if (prod_line.rfind("OS-0-", 0) == 0) return 27.67;
  if (prod_line.rfind("OS-1-", 0) == 0) return 15.806;
  if (prod_line.rfind("OS-2-", 0) == 0) return 13.762;
  return 12.163;  // first generation
}

}  // namespace

std::string_view profile_name(Profile p) {
  switch (p) {
    case Profile::kLegacy: return "LEGACY";
    case Profile::kRng19Rfl8Sig16Nir16: return "RNG19_RFL8_SIG16_NIR16";
    case Profile::kRng19Rfl8Sig16Nir16Dual: return "RNG19_RFL8_SIG16_NIR16_DUAL";
    case Profile::kRng15Rfl8Nir8: return "RNG15_RFL8_NIR8";
  }
  return "?";
}

int Metadata::packet_header_bytes() const { return profile == Profile::kLegacy ? 0 : 32; }
int Metadata::column_header_bytes() const { return profile == Profile::kLegacy ? 16 : 12; }
int Metadata::pixel_bytes() const {
  switch (profile) {
    case Profile::kLegacy: return 12;
    case Profile::kRng19Rfl8Sig16Nir16: return 12;
    case Profile::kRng19Rfl8Sig16Nir16Dual: return 16;
    case Profile::kRng15Rfl8Nir8: return 4;
  }
  return 12;
}
int Metadata::column_footer_bytes() const { return profile == Profile::kLegacy ? 4 : 0; }
int Metadata::packet_footer_bytes() const { return profile == Profile::kLegacy ? 0 : 32; }
int Metadata::column_bytes() const {
  return column_header_bytes() + pixels_per_column * pixel_bytes() + column_footer_bytes();
}
int Metadata::lidar_packet_bytes() const {
  return packet_header_bytes() + columns_per_packet * column_bytes() + packet_footer_bytes();
}
int Metadata::columns_in_window() const {
  return column_first <= column_last ? column_last - column_first + 1
                                     : columns_per_frame - column_first + column_last + 1;
}
int Metadata::packets_per_frame() const {
  return (columns_in_window() + columns_per_packet - 1) / columns_per_packet;
}
bool Metadata::in_window(int id) const {
  if (id < 0 || id >= columns_per_frame) return false;
  return column_first <= column_last ? (id >= column_first && id <= column_last)
                                     : (id >= column_first || id <= column_last);
}

Metadata parse_metadata(std::string_view json_text) {
  json doc;
  try {
    doc = json::parse(json_text);
  } catch (const json::exception& e) {
    throw MetadataError(std::string("metadata: not JSON: ") + e.what());
  }
  if (!doc.is_object()) throw MetadataError("metadata: the document is not a JSON object");

  Metadata m;
  m.prod_line = text(find(doc, {{"prod_line"}, {"sensor_info", "prod_line"}}));
  m.serial = text(find(doc, {{"prod_sn"}, {"sensor_info", "prod_sn"}}));
  m.firmware = text(find(doc, {{"build_rev"}, {"sensor_info", "build_rev"}}));
  const json* init = find(doc, {{"initialization_id"}, {"sensor_info", "initialization_id"}});
  m.initialization_id = static_cast<uint32_t>(integer(init, "initialization_id", 0, 0, 0xffffff));
  m.timestamp_mode = text(find(doc, {{"config_params", "timestamp_mode"}, {"timestamp_mode"}}));

  m.lidar_mode = text(find(doc, {{"lidar_mode"}, {"config_params", "lidar_mode"}}));
  int mode_columns = 0;
  if (!m.lidar_mode.empty()) {
    const auto x = m.lidar_mode.find('x');
    try {
      if (x == std::string::npos) throw std::invalid_argument("no x");
      mode_columns = std::stoi(m.lidar_mode.substr(0, x));
      m.frame_rate_hz = std::stod(m.lidar_mode.substr(x + 1));
    } catch (const std::exception&) {
      throw MetadataError("metadata: 'lidar_mode' = '" + m.lidar_mode + "' is not <columns>x<rate>, e.g. 1024x10");
    }
    if (mode_columns < 16 || mode_columns > 4096 || m.frame_rate_hz < 1 || m.frame_rate_hz > 100) {
      throw MetadataError("metadata: 'lidar_mode' = '" + m.lidar_mode + "' is out of range");
    }
  }

  m.beam_altitude_deg = number_list(find(doc, {{"beam_altitude_angles"}, {"beam_intrinsics", "beam_altitude_angles"}}),
                                    "beam_altitude_angles", 0);
  m.beam_azimuth_deg = number_list(find(doc, {{"beam_azimuth_angles"}, {"beam_intrinsics", "beam_azimuth_angles"}}),
                                   "beam_azimuth_angles", m.beam_altitude_deg.size());
  if (m.beam_altitude_deg.empty() || m.beam_altitude_deg.size() > 256) {
    throw MetadataError("metadata: 'beam_altitude_angles' has " + std::to_string(m.beam_altitude_deg.size()) +
                        " beams, expected 1..256");
  }

  const json* format = find(doc, {{"data_format"}, {"lidar_data_format"}});
  auto fmt = [&](const char* key) -> const json* {
    return format != nullptr && format->contains(key) ? &(*format)[key] : nullptr;
  };
  const int beams = static_cast<int>(m.beam_altitude_deg.size());
  m.pixels_per_column = integer(fmt("pixels_per_column"), "pixels_per_column", beams, 1, 256);
  if (m.pixels_per_column != beams) {
    throw MetadataError("metadata: 'pixels_per_column' = " + std::to_string(m.pixels_per_column) +
                        " but there are " + std::to_string(beams) + " beam angles");
  }
  m.columns_per_packet = integer(fmt("columns_per_packet"), "columns_per_packet", 16, 1, 64);
  m.columns_per_frame = integer(fmt("columns_per_frame"), "columns_per_frame", mode_columns != 0 ? mode_columns : 1024, 16, 4096);
  m.column_first = 0;
  m.column_last = m.columns_per_frame - 1;
  if (const json* w = fmt("column_window")) {
    const auto v = number_list(w, "column_window", 2);
    if (v[0] < 0 || v[1] < 0 || v[0] >= m.columns_per_frame || v[1] >= m.columns_per_frame) {
      throw MetadataError("metadata: 'column_window' is outside 0.." + std::to_string(m.columns_per_frame - 1));
    }
    m.column_first = static_cast<int>(v[0]);
    m.column_last = static_cast<int>(v[1]);
  }

  std::string profile = text(fmt("udp_profile_lidar"));
  if (profile.empty()) profile = text(find(doc, {{"config_params", "udp_profile_lidar"}}));
  if (profile.empty() || profile == "LEGACY") {
    m.profile = Profile::kLegacy;
  } else if (profile == "RNG19_RFL8_SIG16_NIR16") {
    m.profile = Profile::kRng19Rfl8Sig16Nir16;
  } else if (profile == "RNG19_RFL8_SIG16_NIR16_DUAL") {
    m.profile = Profile::kRng19Rfl8Sig16Nir16Dual;
  } else if (profile == "RNG15_RFL8_NIR8") {
    m.profile = Profile::kRng15Rfl8Nir8;
  } else {
    throw MetadataError("metadata: 'udp_profile_lidar' = '" + profile +
                        "' is not one of LEGACY, RNG19_RFL8_SIG16_NIR16, RNG19_RFL8_SIG16_NIR16_DUAL, RNG15_RFL8_NIR8");
  }
  if (m.lidar_packet_bytes() > 65507) throw MetadataError("metadata: a lidar packet would exceed one UDP datagram");

  // Beam origin: beam_to_lidar_transform where the file has it, else the origin offset along x.
  Eigen::Matrix4d beam = Eigen::Matrix4d::Identity();
  const json* origin = find(doc, {{"lidar_origin_to_beam_origin_mm"}, {"beam_intrinsics", "lidar_origin_to_beam_origin_mm"}});
  if (origin != nullptr && !origin->is_number()) throw MetadataError("metadata: 'lidar_origin_to_beam_origin_mm' is not a number");
  beam(0, 3) = origin != nullptr ? origin->get<double>() : default_beam_origin_mm(m.prod_line);
  m.beam_to_lidar = matrix(find(doc, {{"beam_to_lidar_transform"}, {"beam_intrinsics", "beam_to_lidar_transform"}}),
                           "beam_to_lidar_transform", beam);
  // The documented default: the lidar frame is the sensor frame turned 180 deg about z, 36.18 mm up.
  Eigen::Matrix4d lidar_default = Eigen::Matrix4d::Identity();
  lidar_default(0, 0) = -1;
  lidar_default(1, 1) = -1;
  lidar_default(2, 3) = 36.18;
  m.lidar_to_sensor = matrix(find(doc, {{"lidar_to_sensor_transform"}, {"lidar_intrinsics", "lidar_to_sensor_transform"}}),
                             "lidar_to_sensor_transform", lidar_default);
  if (!m.beam_to_lidar.allFinite() || !m.lidar_to_sensor.allFinite()) throw MetadataError("metadata: non-finite transform");

  m.udp_port_lidar = integer(find(doc, {{"udp_port_lidar"}, {"config_params", "udp_port_lidar"}}), "udp_port_lidar", 7502, 0, 65535);
  m.udp_port_imu = integer(find(doc, {{"udp_port_imu"}, {"config_params", "udp_port_imu"}}), "udp_port_imu", 7503, 0, 65535);
  return m;
}

Metadata load_metadata(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw MetadataError("metadata: cannot read " + path);
  std::stringstream s;
  s << in.rdbuf();
  try {
    return parse_metadata(s.str());
  } catch (const MetadataError& e) {
    throw MetadataError(path + ": " + e.what());
  }
}

}  // namespace tg::lidar::ouster
