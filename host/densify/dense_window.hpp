// The densifier: a sliding window of the last N registered frames at full resolution, handed out in
// the current vehicle frame with each point's age. Frames are stored in their own vehicle frame with
// their pose (float points, double poses: no precision lost kilometres down the track). Memory is
// bounded: N slots, each capped at max_points_per_frame, reused as the window slides.
//
// Approach-long evidence (optional): a thin object collects a fraction of a point per frame far ahead
// (a 5 mm bolt about 0.3 points per 10-frame window at 20 m), and what lies ahead of the arm stays
// ahead until the arm reaches it. So the points of the frame about to leave the window that lie near
// the envelope ahead (the caller selects them: keep_evidence) are kept, track-fixed (world frame), and
// handed out with the window until they are older than evidence_max_age_s. Bounded by
// evidence_max_points (oldest batches dropped first).
#pragma once

#include <Eigen/Geometry>

#include <cstdint>
#include <deque>
#include <limits>
#include <span>
#include <vector>

namespace tg::config {
class Node;
}

namespace tg::densify {

struct DensePoint {
  Eigen::Vector3f xyz_m;   // vehicle frame at the time the map was asked for
  int32_t age_ns;          // how long before that time its frame was taken
  uint8_t reflectivity;
  uint8_t tag;
  int8_t head_end;         // +1 end A, -1 end B
  uint8_t frame_slot;      // 0 = newest frame; kEvidenceSlot: kept beyond the window
};

inline constexpr uint8_t kEvidenceSlot = 255;

struct WindowConfig {
  int frames = 10;                      // N: the reference system's 24,000 -> 240,000
  int max_points_per_frame = 400'000;   // beyond: the frame is truncated (counted)
  bool approach_evidence = false;       // keep the selected points of leaving frames (see above)
  double evidence_max_age_s = 15.0;     // 20 m -> 3 m ahead at 5 km/h takes 12 s
  int evidence_max_points = 300'000;
  double evidence_far_m = 35.0;         // points up to this far ahead of the leading face are kept
};

WindowConfig parse_window_config(config::Node& node);

// kJoined: a frame of the newest frame's very instant (another head) was added to that slot.
enum class InsertStatus : uint8_t { kInserted, kTruncated, kOutOfOrder, kEmpty, kJoined };

struct FramePoints {
  int64_t time_ns = 0;
  Eigen::Isometry3d world_from_vehicle = Eigen::Isometry3d::Identity();  // at time_ns
  std::vector<Eigen::Vector3d> xyz_m;      // vehicle frame at time_ns (deskewed)
  std::vector<uint8_t> reflectivity, tag;  // same length as xyz_m, or empty
  std::vector<int8_t> head_end;            // same length as xyz_m, or empty (+1)
};

class DenseWindow {
 public:
  explicit DenseWindow(WindowConfig config = {});

  // Adds the newest frame, dropping the oldest once N are held; a frame of the newest one's time joins
  // its slot (N counts instants, each with every head's frame). Non-finite points are skipped.
  InsertStatus insert(const FramePoints& frame);
  // Every held point in the vehicle frame of world_from_vehicle at time_ns (usually the newest frame):
  // the window's frames newest first, then the evidence (frame_slot kEvidenceSlot).
  void dense_map(const Eigen::Isometry3d& world_from_vehicle, int64_t time_ns, std::vector<DensePoint>& out) const;

  // The points of the oldest frame in dense_map's output, [first, second), when the next new instant
  // drops it (window full, approach evidence on, not kept yet); else an empty range.
  std::pair<size_t, size_t> leaving_range() const;
  // Keeps map[indices] (points of leaving_range() of the dense map made at world_from_vehicle) as
  // evidence. Once per leaving frame (a second call for the same frame does nothing).
  void keep_evidence(std::span<const DensePoint> map, std::span<const uint32_t> indices,
                     const Eigen::Isometry3d& world_from_vehicle);
  size_t evidence_points() const { return evidence_points_; }

  int frames() const { return static_cast<int>(count_); }
  size_t points() const;
  int64_t newest_ns() const;
  int64_t truncated_points() const { return truncated_; }
  const WindowConfig& config() const { return config_; }
  void clear();

 private:
  struct Slot {
    int64_t time_ns = 0;
    Eigen::Isometry3d world_from_vehicle = Eigen::Isometry3d::Identity();
    std::vector<Eigen::Vector3f> xyz_m;
    std::vector<uint8_t> reflectivity, tag;
    std::vector<int8_t> head_end;
  };
  void prune_evidence(int64_t now_ns);
  // k-th held frame, 0 = newest, count_ - 1 = oldest.
  const Slot& slot_at(size_t k) const { return slots_[(newest_ + slots_.size() - k) % slots_.size()]; }

  WindowConfig config_;
  std::deque<Slot> evidence_;    // oldest first; each in the vehicle frame of its world_from_vehicle
  size_t evidence_points_ = 0;
  int64_t evidence_kept_ns_ = std::numeric_limits<int64_t>::min();  // the leaving frame last kept
  std::vector<Slot> slots_;  // ring
  size_t newest_ = 0;
  size_t count_ = 0;
  int64_t truncated_ = 0;
};

}  // namespace tg::densify
