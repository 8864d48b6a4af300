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
  m.clearance_mean_mm = mm(o.clearance_mean_m);
  m.clearance_std_mm = mm(o.clearance_std_m);
  for (int i = 0; i < 3; ++i) {
    m.centroid_mm[i] = mm(o.centroid_m[i]);
    m.size_mm[i] = mm(o.box.extent_m[i]);  // largest first
  }
  const Eigen::Quaterniond q = o.box.rotation().normalized();
  m.orientation[0] = static_cast<float>(q.w());
  m.orientation[1] = static_cast<float>(q.x());
  m.orientation[2] = static_cast<float>(q.y());
  m.orientation[3] = static_cast<float>(q.z());
  m.volume_cm3 = static_cast<float>(o.volume_m3 * 1e6);
  m.points = o.points;
  m.chainage_m = 0.5 * (o.chainage_near_m + o.chainage_far_m);
  return m;
}

}  // namespace

tg::obstacle_list to_obstacle_list(const pipeline::CycleOutput& c, int64_t cycle_number) {
  tg::obstacle_list l{};
  // The positions are in the vehicle frame of the map's time: a list stamped with the cycle's time
  // when the cycle's scan was refused put every report one cycle's travel off (0.28 m at 10 km/h).
  l.timestamp_ns = c.map_time_ns != 0 ? c.map_time_ns : c.time_ns;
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
  const int urgent = c.command.urgent_index();
  r.urgent_track_id = urgent >= 0 ? c.obstacles[static_cast<size_t>(urgent)].track_id : 0;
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
  // One report per direction: the most urgent obstacle ahead of each end (warning or notice).
  for (int d = 0; d < modbus_map::kDirections; ++d) {
    const int i = c.command.urgent[static_cast<size_t>(d)];
    if (i < 0) continue;
    const auto& o = c.obstacles[static_cast<size_t>(i)];
    auto& u = cmd.urgent[static_cast<size_t>(d)];
    u.valid = true;
    u.obstacle_class = static_cast<uint16_t>(o.obstacle_class);
    u.risk = static_cast<uint16_t>(o.risk_level);
    u.actuator = static_cast<int16_t>(o.actuator);
    u.distance_ahead_mm = static_cast<uint32_t>(std::clamp(mm(o.distance_ahead_m), 0, 100000));
    u.clearance_mm = mm16(o.clearance_m);
    u.lateral_mm = mm16(o.lateral_m);
    u.vertical_mm = mm16(o.vertical_m);
    // Along the track, lateral, vertical: the axis-aligned extent in the vehicle frame.
    const Eigen::Vector3d size = o.max_m - o.min_m;
    for (int k = 0; k < 3; ++k) u.size_mm[static_cast<size_t>(k)] = mmu16(size[k]);
    u.track_id = static_cast<uint32_t>(std::max(0, o.track_id));
    u.chainage_mm = mm(0.5 * (o.chainage_near_m + o.chainage_far_m));
  }
  return cmd;
}

}  // namespace tg::output
