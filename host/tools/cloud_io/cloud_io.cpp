#include "host/tools/cloud_io/cloud_io.hpp"

#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace tg::cloud_io {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) { throw std::runtime_error(path + ": " + what); }

}  // namespace

Cloud read_pcd(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot open");
  std::vector<std::string> fields;
  std::vector<int> sizes;
  std::vector<char> types;
  size_t points = 0;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    if (key.empty() || key[0] == '#') continue;
    if (key == "FIELDS") {
      for (std::string f; ls >> f;) fields.push_back(f);
    } else if (key == "SIZE") {
      for (int s; ls >> s;) sizes.push_back(s);
    } else if (key == "TYPE") {
      for (char t; ls >> t;) types.push_back(t);
    } else if (key == "COUNT") {
      for (int c; ls >> c;) {
        if (c != 1) fail(path, "COUNT other than 1 is not supported");
      }
    } else if (key == "POINTS") {
      ls >> points;
    } else if (key == "DATA") {
      std::string kind;
      ls >> kind;
      if (kind != "binary") fail(path, "DATA " + kind + " (only binary is supported)");
      break;
    }
  }
  if (fields.size() != sizes.size() || fields.size() != types.size() || fields.size() < 3) fail(path, "malformed header");
  size_t stride = 0;
  int ix = -1, iy = -1, iz = -1, ii = -1;
  std::vector<size_t> offsets;
  for (size_t f = 0; f < fields.size(); ++f) {
    offsets.push_back(stride);
    stride += static_cast<size_t>(sizes[f]);
    const bool is_float = types[f] == 'F' && sizes[f] == 4;
    if (fields[f] == "x" && is_float) ix = static_cast<int>(f);
    if (fields[f] == "y" && is_float) iy = static_cast<int>(f);
    if (fields[f] == "z" && is_float) iz = static_cast<int>(f);
    if (fields[f] == "intensity" && is_float) ii = static_cast<int>(f);
  }
  if (ix < 0 || iy < 0 || iz < 0) fail(path, "no float32 x y z fields");
  std::vector<char> data(points * stride);
  in.read(data.data(), static_cast<std::streamsize>(data.size()));
  if (static_cast<size_t>(in.gcount()) != data.size()) fail(path, "truncated: fewer bytes than POINTS x record size");
  Cloud c;
  c.xyz_m.reserve(points);
  auto get = [&](size_t p, int f) {
    float v;
    std::memcpy(&v, data.data() + p * stride + offsets[static_cast<size_t>(f)], 4);
    return v;
  };
  for (size_t p = 0; p < points; ++p) {
    c.xyz_m.emplace_back(get(p, ix), get(p, iy), get(p, iz));
    if (ii >= 0) c.intensity.push_back(get(p, ii));
  }
  return c;
}

Cloud read_kitti_bin(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) fail(path, "cannot open");
  const auto bytes = static_cast<size_t>(in.tellg());
  if (bytes % 16 != 0) fail(path, "size is not a multiple of 16 bytes (float32 x y z intensity)");
  in.seekg(0);
  std::vector<float> v(bytes / 4);
  in.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(bytes));
  Cloud c;
  c.xyz_m.reserve(bytes / 16);
  for (size_t i = 0; i + 3 < v.size(); i += 4) {
    c.xyz_m.emplace_back(v[i], v[i + 1], v[i + 2]);
    c.intensity.push_back(v[i + 3]);
  }
  return c;
}

std::vector<Eigen::Isometry3d> read_kitti_poses(const std::string& path) {
  std::ifstream in(path);
  if (!in) fail(path, "cannot open");
  std::vector<Eigen::Isometry3d> poses;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    double m[12];
    int n = 0;
    while (n < 12 && ls >> m[n]) ++n;
    if (n == 0) continue;
    if (n != 12) fail(path, "line " + std::to_string(poses.size() + 1) + " has " + std::to_string(n) + " numbers, expected 12");
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    for (int r = 0; r < 3; ++r) {
      for (int col = 0; col < 4; ++col) t.matrix()(r, col) = m[r * 4 + col];
    }
    poses.push_back(t);
  }
  return poses;
}

Eigen::Isometry3d read_matrix4(const std::string& path) {
  std::ifstream in(path);
  if (!in) fail(path, "cannot open");
  Eigen::Matrix4d m;
  for (int i = 0; i < 16; ++i) {
    if (!(in >> m(i / 4, i % 4))) fail(path, "expected 16 numbers (a 4x4 matrix)");
  }
  Eigen::Isometry3d t;
  t.matrix() = m;
  return t;
}

PoseError pose_error(const Eigen::Isometry3d& estimate, const Eigen::Isometry3d& reference) {
  const Eigen::Isometry3d d = reference.inverse() * estimate;
  return {d.translation().norm(), Eigen::AngleAxisd(d.linear()).angle() * 180.0 / M_PI};
}

}  // namespace tg::cloud_io
