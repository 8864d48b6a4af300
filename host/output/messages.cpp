#include "host/output/messages.hpp"

#include <tg/obstacle.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace tg::output {
namespace {

int32_t mm(double m) {
  return static_cast<int32_t>(std::clamp(std::lround(m * 1000.0), static_cast<long>(std::numeric_limits<int32_t>::min()),
                                         static_cast<long>(std::numeric_limits<int32_t>::max())));
}
int16_t mm16(double m) { return static_cast<int16_t>(std::clamp(mm(m), -32768, 32767)); }
uint16_t mmu16(double m) { return static_cast<uint16_t>(std::clamp(mm(m), 0, 65535)); }

tg::obstacle to_message(const features::Obstacle& o, double margin_m) {
  tg::obstacle m{};
  m.track_id = o.track_id;
  m.obstacle_class = o.obstacle_class;
  m.risk_level = o.risk_level;
  m.actuator = static_cast<int8_t>(o.actuator);
  m.distance_ahead_mm = mm(o.distance_ahead_m);
  m.clearance_mm = mm(o.clearance_m);
  m.clearance_inflated_mm = mm(o.clearance_m - margin_m);
  m.clearance_now_mm = mm(o.clearance_now_m);
  m.clearance_mean_mm = m.clearance_mm;
  m.clearance_std_mm = 0;
  const Eigen::Vector3d size = o.max_m - o.min_m;
  for (int i = 0; i < 3; ++i) {
    m.centroid_mm[i] = mm(o.centroid_m[i]);
    m.size_mm[i] = mm(size[i]);
  }
  std::sort(m.size_mm, m.size_mm + 3, std::greater<>());
  m.orientation[0] = 1;
  m.orientation[1] = m.orientation[2] = m.orientation[3] = 0;
  m.volume_cm3 = static_cast<float>(size.prod() * 1e6);
  m.points = o.points;
  m.chainage_m = 0.5 * (o.chainage_near_m + o.chainage_far_m);
  return m;
}

}  // namespace

tg::obstacle_list to_obstacle_list(const pipeline::CycleOutput& c, int64_t cycle_number) {
  tg::obstacle_list l{};
  l.timestamp_ns = c.time_ns;
  l.cycle = cycle_number;
  l.direction = static_cast<int8_t>(c.direction);
  l.map_points = c.map_points;
  l.map_frames = c.map_frames;
  const int n = std::min<int>(static_cast<int>(c.obstacles.size()), tg::obstacle_list::MAX_OBSTACLES);
  l.dropped = static_cast<int32_t>(c.obstacles.size()) - n;
  l.nobstacles = n;
  l.obstacles.reserve(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) l.obstacles.push_back(to_message(c.obstacles[static_cast<size_t>(i)], c.margin_m));
  return l;
}

tg::risk_decision to_risk_decision(const pipeline::CycleOutput& c, int64_t cycle_number) {
  tg::risk_decision r{};
  r.timestamp_ns = c.time_ns;
  r.cycle = cycle_number;
  r.direction = static_cast<int8_t>(c.direction);
  r.risk_level = c.command.risk_level;
  r.failsafe = false;
  for (int a = 0; a < 4; ++a) r.retraction_mm[a] = c.command.retraction_mm[static_cast<size_t>(a)];
  r.urgent_track_id = c.command.urgent >= 0 ? c.obstacles[static_cast<size_t>(c.command.urgent)].track_id : 0;
  r.reason = c.command.reason;
  return r;
}

modbus_map::HostCommand to_host_command(const pipeline::CycleOutput& c, uint16_t sequence, uint16_t failsafe_reasons) {
  modbus_map::HostCommand cmd;
  if (failsafe_reasons != 0) {
    cmd = modbus_map::failsafe_command(failsafe_reasons);
  } else {
    cmd.state = modbus_map::SystemState::kRun;
    cmd.failsafe = false;
    cmd.failsafe_reasons = 0;
    for (int a = 0; a < modbus_map::kActuators; ++a) {
      cmd.retraction_mm[static_cast<size_t>(a)] = static_cast<uint16_t>(
          std::clamp<int32_t>(c.command.retraction_mm[static_cast<size_t>(a)], 0, modbus_map::kMaxRetractionMm));
    }
  }
  cmd.sequence = sequence;
  cmd.leading_direction = static_cast<int16_t>(c.direction);
  cmd.overall_risk = static_cast<uint16_t>(c.command.risk_level);
  if (c.command.urgent >= 0) {
    const auto& o = c.obstacles[static_cast<size_t>(c.command.urgent)];
    auto& u = cmd.urgent[c.direction < 0 ? 1 : 0];
    u.valid = true;
    u.obstacle_class = static_cast<uint16_t>(o.obstacle_class);
    u.risk = static_cast<uint16_t>(o.risk_level);
    u.actuator = static_cast<int16_t>(o.actuator);
    u.distance_ahead_mm = static_cast<uint32_t>(std::clamp(mm(o.distance_ahead_m), 0, 100000));
    u.clearance_mm = mm16(o.clearance_m);
    u.lateral_mm = mm16(o.centroid_m.y());
    u.vertical_mm = mm16(o.centroid_m.z());
    const Eigen::Vector3d size = o.max_m - o.min_m;
    for (int i = 0; i < 3; ++i) u.size_mm[static_cast<size_t>(i)] = mmu16(size[i]);
    u.track_id = static_cast<uint32_t>(std::max(0, o.track_id));
    u.chainage_mm = mm(0.5 * (o.chainage_near_m + o.chainage_far_m));
  }
  return cmd;
}

}  // namespace tg::output
