#include "host/ego_motion/ego_motion_message.hpp"

#include "common/pose.hpp"

namespace tg::ego {

tg::ego_motion to_message(const EgoMotionSummary& s, int64_t cycle, int map_points, int map_frames, double time_ms) {
  tg::ego_motion m{};
  m.timestamp_ns = s.time_ns;
  m.cycle = cycle;
  m.status = static_cast<int8_t>(s.status);
  pose::to_row_major_3x4(s.world_from_vehicle, m.world_from_vehicle);
  m.score_m = s.score_m;
  m.inlier_fraction = static_cast<float>(s.inlier_fraction);
  m.points = s.points;
  m.points_not_finite = s.points_not_finite;
  m.keypoints = s.keypoints;
  m.iterations = static_cast<int16_t>(s.iterations);
  m.converged = s.converged;
  m.odometry_used = s.odometry_used;
  m.keyframe = s.keyframe;
  m.degenerate_axes = static_cast<int8_t>(s.degenerate_axes);
  m.degenerate_count = static_cast<int8_t>(s.degenerate_count);
  m.min_eigen_ratio = static_cast<float>(s.min_eigen_ratio);
  m.correction_m = static_cast<float>(s.correction_m);
  m.speed_m_s = static_cast<float>(s.speed_m_s);
  m.map_points = map_points;
  m.map_frames = static_cast<int16_t>(map_frames);
  m.time_ms = static_cast<float>(time_ms);
  return m;
}

}  // namespace tg::ego
