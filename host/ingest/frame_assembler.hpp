// Reassembles LiDAR frames from their chunks (tg::lidar_chunk). Tolerates what UDP multicast does:
// a lost chunk (the frame is released incomplete after a timeout or when newer frames push it out),
// a duplicated chunk (ignored), chunks out of order (placed by index), chunks of a frame already
// released (dropped as late), inconsistent or oversized chunks (dropped as malformed), and a head
// that restarts (new head_boot_ns). Every case is counted. Pure: time is passed in.
#pragma once

#include <tg/lidar_chunk.hpp>

#include <Eigen/Geometry>

#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <vector>

namespace tg::ingest {

struct FramePoint {
  Eigen::Vector3f xyz_m;   // LiDAR frame, metres
  int32_t time_offset_ns;  // after the frame start
  uint8_t reflectivity;
  uint8_t tag;
};

struct AssembledFrame {
  std::string head_id;
  int64_t head_boot_ns = 0;
  int64_t frame_id = 0;
  int64_t start_ns = 0;
  int32_t duration_ns = 0;
  Eigen::Isometry3d vehicle_from_lidar = Eigen::Isometry3d::Identity();
  int chunks_expected = 0;
  int chunks_received = 0;
  int32_t points_expected = 0;
  std::vector<FramePoint> points;  // in chunk order, whatever order the chunks arrived in
  bool complete() const { return chunks_received == chunks_expected; }
};

struct AssemblerCounters {
  int64_t chunks = 0;              // chunks accepted
  int64_t frames_complete = 0;
  int64_t frames_incomplete = 0;   // released with chunks missing
  int64_t chunks_missing = 0;      // chunks never received of released frames
  int64_t chunks_duplicate = 0;
  int64_t chunks_late = 0;         // for a frame already released, or from a previous boot of the head
  int64_t chunks_malformed = 0;
  int64_t head_restarts = 0;
};

struct AssemblerConfig {
  int64_t timeout_ns = 150'000'000;  // release an incomplete frame this long after its first chunk
  int max_pending_per_head = 3;      // frames waiting for chunks; a newer one pushes the oldest out
  int max_chunks_per_frame = 256;
};

class FrameAssembler {
 public:
  explicit FrameAssembler(AssemblerConfig config = {});

  // Adds a chunk received at now_ns (monotonic). Returns the frames this releases, oldest first.
  // why: set to a description when the chunk was rejected (malformed or late), else cleared.
  std::vector<AssembledFrame> add(const tg::lidar_chunk& chunk, int64_t now_ns, std::string* why = nullptr);
  // Releases frames whose timeout has passed.
  std::vector<AssembledFrame> flush(int64_t now_ns);

  const AssemblerCounters& counters() const { return counters_; }
  const AssemblerCounters& counters(const std::string& head_id) const;

 private:
  struct Pending {
    AssembledFrame frame;
    std::vector<std::vector<FramePoint>> chunk_points;
    std::vector<bool> have;
    int32_t points_so_far = 0;
    int64_t first_chunk_ns = 0;
  };
  struct HeadState {
    int64_t boot_ns = 0;
    int64_t released_up_to = -1;  // frames with id <= this were released
    std::deque<Pending> pending;  // ordered by frame_id
    AssemblerCounters counters;
  };

  void release(HeadState& head, std::vector<AssembledFrame>& out);
  void count(HeadState& head, int64_t AssemblerCounters::*field, int64_t n = 1);

  AssemblerConfig config_;
  std::map<std::string, HeadState> heads_;
  AssemblerCounters counters_;
};

}  // namespace tg::ingest
