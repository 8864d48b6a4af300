#include "firmware/head/lidar_chunker.hpp"

#include <algorithm>
#include <cmath>

#include "common/pose.hpp"

namespace tg::head {
namespace {

int32_t to_mm(float metres) {
  return static_cast<int32_t>(std::lround(static_cast<double>(metres) * 1000.0));
}

}  // namespace

std::vector<tg::lidar_chunk> chunk_frame(const lidar::LidarFrame& frame, const FrameIdentity& id, int max_points) {
  const int total = static_cast<int>(frame.points.size());
  const int count = std::max(1, (total + max_points - 1) / max_points);
  const int per_chunk = (total + count - 1) / count;
  std::vector<tg::lidar_chunk> chunks(static_cast<size_t>(count));
  for (int c = 0; c < count; ++c) {
    auto& m = chunks[static_cast<size_t>(c)];
    m.frame_start_ns = frame.start_ns;
    m.frame_duration_ns = frame.duration_ns;
    m.head_id = id.head_id;
    m.head_boot_ns = id.head_boot_ns;
    m.frame_id = id.frame_id;
    m.chunk_index = static_cast<int16_t>(c);
    m.chunk_count = static_cast<int16_t>(count);
    m.frame_points = total;
    pose::to_row_major_3x4(id.vehicle_from_lidar, m.veh_from_lidar);
    const int first = c * per_chunk;
    const int n = std::clamp(total - first, 0, per_chunk);
    m.npoints = n;
    m.x_mm.resize(static_cast<size_t>(n));
    m.y_mm.resize(static_cast<size_t>(n));
    m.z_mm.resize(static_cast<size_t>(n));
    m.reflectivity.resize(static_cast<size_t>(n));
    m.tag.resize(static_cast<size_t>(n));
    m.time_offset_ns.resize(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) {
      const auto& p = frame.points[static_cast<size_t>(first + i)];
      const auto k = static_cast<size_t>(i);
      m.x_mm[k] = to_mm(p.x_m);
      m.y_mm[k] = to_mm(p.y_m);
      m.z_mm[k] = to_mm(p.z_m);
      m.reflectivity[k] = p.reflectivity;
      m.tag[k] = p.tag;
      m.time_offset_ns[k] = p.time_offset_ns;
    }
  }
  return chunks;
}

}  // namespace tg::head
