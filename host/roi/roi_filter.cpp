#include "host/roi/roi_filter.hpp"

#include <tg/lidar_chunk.hpp>

#include "common/config.hpp"

namespace tg::roi {
namespace {

Box parse_box(config::Node& n, const std::string& fallback_name) {
  Box b;
  b.name = n.text("name", fallback_name);
  const auto lo = n.numbers("min_m", 3, {-100, 100, "m"});
  const auto hi = n.numbers("max_m", 3, {-100, 100, "m"});
  for (int i = 0; i < 3; ++i) {
    if (hi[i] <= lo[i]) throw config::Error(n.key_path("max_m"), std::to_string(hi[i]), "every max_m above min_m");
    b.min_m[i] = static_cast<float>(lo[i]);
    b.max_m[i] = static_cast<float>(hi[i]);
  }
  n.finish();
  return b;
}

}  // namespace

RoiConfig parse_roi_config(config::Node& n) {
  RoiConfig c;
  c.max_range_m = static_cast<float>(n.number("max_range_m", {1, 500, "m"}, c.max_range_m));
  c.min_range_m = static_cast<float>(n.number("min_range_m", {0, 10, "m"}, c.min_range_m));
  if (auto keep = n.optional_map("keep_box")) c.keep = parse_box(*keep, "keep");
  for (auto& b : n.list("exclude_boxes", false)) c.exclude.push_back(parse_box(b, "exclude"));
  c.drop_noise_tag = n.boolean("drop_noise_tag", true);
  n.finish();
  return c;
}

bool keep_point(const RoiConfig& c, const Eigen::Vector3f& p_lidar, const Eigen::Vector3f& p_vehicle, uint8_t tag,
                RoiCounters& k) {
  if (!p_vehicle.allFinite()) {
    ++k.not_finite;
    return false;
  }
  if (c.drop_noise_tag && tag == tg::lidar_chunk::TAG_NOISE) {
    ++k.noise;
    return false;
  }
  const float r2 = p_lidar.squaredNorm();
  if (r2 > c.max_range_m * c.max_range_m || r2 < c.min_range_m * c.min_range_m) {
    ++k.out_of_range;
    return false;
  }
  if (!c.keep.contains(p_vehicle)) {
    ++k.outside_box;
    return false;
  }
  for (const auto& b : c.exclude) {
    if (b.contains(p_vehicle)) {
      ++k.excluded;
      return false;
    }
  }
  ++k.kept;
  return true;
}

}  // namespace tg::roi
