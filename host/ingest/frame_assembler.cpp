#include "host/ingest/frame_assembler.hpp"

#include <algorithm>

#include "common/pose.hpp"

namespace tg::ingest {
namespace {

// Returns a description of what is wrong with the chunk on its own, or "" when it is well-formed.
std::string check_chunk(const tg::lidar_chunk& c, int max_chunks) {
  if (c.head_id.empty()) return "empty head_id";
  if (c.chunk_count < 1 || c.chunk_count > max_chunks) {
    return "chunk_count " + std::to_string(c.chunk_count) + " outside 1.." + std::to_string(max_chunks);
  }
  if (c.chunk_index < 0 || c.chunk_index >= c.chunk_count) {
    return "chunk_index " + std::to_string(c.chunk_index) + " outside 0.." + std::to_string(c.chunk_count - 1);
  }
  if (c.npoints < 0 || c.npoints > tg::lidar_chunk::MAX_POINTS) {
    return "npoints " + std::to_string(c.npoints) + " outside 0.." + std::to_string(tg::lidar_chunk::MAX_POINTS);
  }
  if (c.frame_points < c.npoints) {
    return "npoints " + std::to_string(c.npoints) + " above frame_points " + std::to_string(c.frame_points);
  }
  if (c.frame_duration_ns <= 0) return "frame_duration_ns " + std::to_string(c.frame_duration_ns) + " not positive";
  if (!pose::is_rigid(c.veh_from_lidar)) return "veh_from_lidar is not a rigid transform";
  return {};
}

}  // namespace

FrameAssembler::FrameAssembler(AssemblerConfig config) : config_(config) {}

const AssemblerCounters& FrameAssembler::counters(const std::string& head_id) const {
  static const AssemblerCounters kNone{};
  auto it = heads_.find(head_id);
  return it == heads_.end() ? kNone : it->second.counters;
}

void FrameAssembler::count(HeadState& head, int64_t AssemblerCounters::*field, int64_t n) {
  head.counters.*field += n;
  counters_.*field += n;
}

void FrameAssembler::release(HeadState& head, std::vector<AssembledFrame>& out) {
  Pending p = std::move(head.pending.front());
  head.pending.pop_front();
  head.released_up_to = std::max(head.released_up_to, p.frame.frame_id);
  size_t n = 0;
  for (const auto& c : p.chunk_points) n += c.size();
  p.frame.points.reserve(n);
  for (auto& c : p.chunk_points) p.frame.points.insert(p.frame.points.end(), c.begin(), c.end());
  if (p.frame.complete()) {
    count(head, &AssemblerCounters::frames_complete);
  } else {
    count(head, &AssemblerCounters::frames_incomplete);
    count(head, &AssemblerCounters::chunks_missing, p.frame.chunks_expected - p.frame.chunks_received);
  }
  out.push_back(std::move(p.frame));
}

std::vector<AssembledFrame> FrameAssembler::add(const tg::lidar_chunk& c, int64_t now_ns, std::string* why) {
  std::vector<AssembledFrame> out;
  if (why) why->clear();
  const std::string problem = check_chunk(c, config_.max_chunks_per_frame);
  HeadState& head = heads_[c.head_id];
  if (!problem.empty()) {
    count(head, &AssemblerCounters::chunks_malformed);
    if (why) *why = problem;
    return out;
  }
  if (head.boot_ns != c.head_boot_ns) {
    if (c.head_boot_ns < head.boot_ns) {  // a straggler from before the head restarted
      count(head, &AssemblerCounters::chunks_late);
      if (why) *why = "chunk from a previous start of head " + c.head_id;
      return out;
    }
    if (head.boot_ns != 0) count(head, &AssemblerCounters::head_restarts);
    while (!head.pending.empty()) release(head, out);
    head.boot_ns = c.head_boot_ns;
    head.released_up_to = -1;
  }
  if (c.frame_id <= head.released_up_to) {
    count(head, &AssemblerCounters::chunks_late);
    if (why) *why = "chunk of frame " + std::to_string(c.frame_id) + " which was already released";
    return out;
  }

  auto it = std::find_if(head.pending.begin(), head.pending.end(),
                         [&](const Pending& p) { return p.frame.frame_id >= c.frame_id; });
  if (it == head.pending.end() || it->frame.frame_id != c.frame_id) {
    Pending p;
    p.frame.head_id = c.head_id;
    p.frame.head_boot_ns = c.head_boot_ns;
    p.frame.frame_id = c.frame_id;
    p.frame.start_ns = c.frame_start_ns;
    p.frame.duration_ns = c.frame_duration_ns;
    p.frame.vehicle_from_lidar = pose::from_row_major_3x4(c.veh_from_lidar);
    p.frame.chunks_expected = c.chunk_count;
    p.frame.points_expected = c.frame_points;
    p.chunk_points.resize(static_cast<size_t>(c.chunk_count));
    p.have.assign(static_cast<size_t>(c.chunk_count), false);
    p.first_chunk_ns = now_ns;
    it = head.pending.insert(it, std::move(p));
  }
  Pending& p = *it;
  const bool consistent = p.frame.chunks_expected == c.chunk_count && p.frame.points_expected == c.frame_points &&
                          p.frame.start_ns == c.frame_start_ns;
  if (!consistent) {
    count(head, &AssemblerCounters::chunks_malformed);
    if (why) *why = "chunk disagrees with earlier chunks of frame " + std::to_string(c.frame_id) + " (count, points or start)";
    return out;
  }
  const auto idx = static_cast<size_t>(c.chunk_index);
  if (p.have[idx]) {
    count(head, &AssemblerCounters::chunks_duplicate);
    return out;
  }
  if (p.points_so_far + c.npoints > p.frame.points_expected) {
    count(head, &AssemblerCounters::chunks_malformed);
    if (why) *why = "chunk would make frame " + std::to_string(c.frame_id) + " larger than its frame_points";
    return out;
  }
  auto& pts = p.chunk_points[idx];
  pts.resize(static_cast<size_t>(c.npoints));
  const auto dur = c.frame_duration_ns;
  for (size_t i = 0; i < pts.size(); ++i) {
    pts[i].xyz_m = Eigen::Vector3f(static_cast<float>(c.x_mm[i]) * 1e-3f, static_cast<float>(c.y_mm[i]) * 1e-3f,
                                   static_cast<float>(c.z_mm[i]) * 1e-3f);
    pts[i].time_offset_ns = std::clamp(c.time_offset_ns[i], 0, dur);
    pts[i].reflectivity = c.reflectivity[i];
    pts[i].tag = c.tag[i];
  }
  p.have[idx] = true;
  p.points_so_far += c.npoints;
  ++p.frame.chunks_received;
  count(head, &AssemblerCounters::chunks);

  // Release complete frames at the front, and push out the oldest when too many are pending.
  while (!head.pending.empty() &&
         (head.pending.front().frame.complete() ||
          static_cast<int>(head.pending.size()) > config_.max_pending_per_head)) {
    release(head, out);
  }
  return out;
}

std::vector<AssembledFrame> FrameAssembler::flush(int64_t now_ns) {
  std::vector<AssembledFrame> out;
  for (auto& [id, head] : heads_) {
    while (!head.pending.empty() && now_ns - head.pending.front().first_chunk_ns >= config_.timeout_ns) {
      release(head, out);
    }
  }
  return out;
}

}  // namespace tg::ingest
