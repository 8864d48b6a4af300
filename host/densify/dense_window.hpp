// The densifier: a sliding window of the last N registered frames at full resolution, handed out in
// the current vehicle frame with each point's age. Frames are stored in their own vehicle frame with
// their pose (float points, double poses: no precision lost kilometres down the track). Memory is
// bounded: N slots, each capped at max_points_per_frame, reused as the window slides.
#pragma once

#include <Eigen/Geometry>

#include <cstdint>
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
  uint8_t frame_slot;      // 0 = newest frame
};

struct WindowConfig {
  int frames = 10;                      // N: the reference system's 24,000 -> 240,000
  int max_points_per_frame = 400'000;   // beyond: the frame is truncated (counted)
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
  // Every held point in the vehicle frame of world_from_vehicle at time_ns (usually the newest frame).
  void dense_map(const Eigen::Isometry3d& world_from_vehicle, int64_t time_ns, std::vector<DensePoint>& out) const;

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
  WindowConfig config_;
  std::vector<Slot> slots_;  // ring
  size_t newest_ = 0;
  size_t count_ = 0;
  int64_t truncated_ = 0;
};

}  // namespace tg::densify
