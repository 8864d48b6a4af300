// Tracking: the same obstacle seen in successive cycles keeps one id, and its clearance is smoothed
// over the last few seconds (the reference system reports a 3 s mean and standard deviation).
// The clearance it reports is the least its track showed over the last clearance_hold_s: the
// deepest part of a round or thin object is its silhouette seen edge-on from along the track
// (a frame's tube, a bolt's tip), sampled in one cycle and missed in the next, so one cycle's
// clearance is biased to the unsafe side. Not for cables and changes of cross-section (a long side or
// a surface, sampled in every cycle). The mean and standard deviation are of the cycles' own.
// Obstacles are associated in track-fixed coordinates (chainage, lateral, vertical), which do not
// move as the train does: a detection joins the track whose box, grown by the gate, it overlaps,
// nearest centroid first. A track not seen for max_coast_s, or passed by the arm, ends.
// Stateful; time and chainage are inputs.
#pragma once

#include <cstdint>
#include <deque>
#include <vector>

#include "host/features/obstacle.hpp"

namespace tg::config {
class Node;
}

namespace tg::tracking {

struct TrackerConfig {
  double gate_m = 0.15;        // boxes nearer than this are the same obstacle
  double window_s = 3.0;       // clearance statistics over this much of the track's history
  double max_coast_s = 1.0;    // a track unseen this long ends
  double clearance_hold_s = 0.5;  // clearance_m: the least of the track's over this long (0: this cycle's); not cables, lining patches
};

TrackerConfig parse_tracker_config(config::Node& node);

class Tracker {
 public:
  explicit Tracker(TrackerConfig config = {});
  // Sets track_id, clearance_mean_m and clearance_std_m of every obstacle, and lowers clearance_m to
  // the least its track showed over the hold.
  void update(std::vector<features::Obstacle>& obstacles, int64_t time_ns);
  size_t tracks() const { return tracks_.size(); }

 private:
  struct Sample {
    int64_t time_ns;
    double clearance_m;
  };
  struct Track {
    int32_t id;
    int8_t direction;
    double s_lo, s_hi, y_lo, y_hi, z_lo, z_hi;  // track-fixed box (chainage, lateral, vertical)
    double s_c, y_c, z_c;
    int64_t last_ns;
    std::deque<Sample> history;
  };
  TrackerConfig config_;
  std::vector<Track> tracks_;
  int32_t next_id_ = 1;
};

}  // namespace tg::tracking
