// The per-cycle ego-motion message (proto/ego_motion.lcm) from the pipeline's summary.
#pragma once

#include <tg/ego_motion.hpp>

#include "host/ego_motion/ego_motion.hpp"

namespace tg::ego {

tg::ego_motion to_message(const EgoMotionSummary& s, int64_t cycle, int map_points, int map_frames, double time_ms);

}  // namespace tg::ego
