#include "host/densify/dense_window.hpp"

#include <algorithm>
#include <limits>

#include "common/config.hpp"

namespace tg::densify {

WindowConfig parse_window_config(config::Node& n) {
  WindowConfig c;
  c.frames = static_cast<int>(n.integer("frames", {1, 100}, c.frames));
  c.max_points_per_frame = static_cast<int>(n.integer("max_points_per_frame", {1000, 5'000'000}, c.max_points_per_frame));
  c.approach_evidence = n.boolean("approach_evidence", c.approach_evidence);
  c.evidence_max_age_s = n.number("evidence_max_age_s", {0.1, 120.0}, c.evidence_max_age_s);
  c.evidence_max_points = static_cast<int>(n.integer("evidence_max_points", {1000, 5'000'000}, c.evidence_max_points));
  c.evidence_far_m = n.number("evidence_far_m", {1.0, 200.0}, c.evidence_far_m);
  n.finish();
  return c;
}

DenseWindow::DenseWindow(WindowConfig config) : config_(config), slots_(static_cast<size_t>(std::max(1, config.frames))) {}

void DenseWindow::clear() {
  count_ = 0;
  newest_ = 0;
  evidence_.clear();
  evidence_points_ = 0;
  evidence_kept_ns_ = std::numeric_limits<int64_t>::min();
}

size_t DenseWindow::points() const {
  size_t n = evidence_points_;
  for (size_t k = 0; k < count_; ++k) n += slot_at(k).xyz_m.size();
  return n;
}

std::pair<size_t, size_t> DenseWindow::leaving_range() const {
  if (!config_.approach_evidence || count_ < slots_.size()) return {0, 0};
  const Slot& oldest = slot_at(count_ - 1);
  if (oldest.time_ns == evidence_kept_ns_) return {0, 0};
  size_t first = 0;
  for (size_t k = 0; k + 1 < count_; ++k) first += slot_at(k).xyz_m.size();
  return {first, first + oldest.xyz_m.size()};
}

void DenseWindow::keep_evidence(std::span<const DensePoint> map, std::span<const uint32_t> indices,
                                const Eigen::Isometry3d& world_from_vehicle) {
  const auto [first, last] = leaving_range();
  if (first == last) return;
  const Slot& oldest = slot_at(count_ - 1);
  evidence_kept_ns_ = oldest.time_ns;
  Slot batch;
  batch.time_ns = oldest.time_ns;
  batch.world_from_vehicle = world_from_vehicle;  // the points are in the map's vehicle frame
  for (uint32_t i : indices) {
    if (i < first || i >= last || i >= map.size()) continue;
    const DensePoint& p = map[i];
    batch.xyz_m.push_back(p.xyz_m);
    batch.reflectivity.push_back(p.reflectivity);
    batch.tag.push_back(p.tag);
    batch.head_end.push_back(p.head_end);
  }
  evidence_points_ += batch.xyz_m.size();
  evidence_.push_back(std::move(batch));
  prune_evidence(newest_ns());
}

void DenseWindow::prune_evidence(int64_t now_ns) {
  const auto max_age_ns = static_cast<int64_t>(config_.evidence_max_age_s * 1e9);
  while (!evidence_.empty() && (now_ns - evidence_.front().time_ns > max_age_ns ||
                                evidence_points_ > static_cast<size_t>(config_.evidence_max_points))) {
    evidence_points_ -= evidence_.front().xyz_m.size();
    evidence_.pop_front();
  }
}

int64_t DenseWindow::newest_ns() const { return count_ ? slots_[newest_].time_ns : std::numeric_limits<int64_t>::min(); }

InsertStatus DenseWindow::insert(const FramePoints& f) {
  const bool joins = count_ > 0 && f.time_ns == slots_[newest_].time_ns;
  if (count_ > 0 && f.time_ns < slots_[newest_].time_ns) return InsertStatus::kOutOfOrder;
  size_t finite = 0;
  for (const auto& p : f.xyz_m) finite += p.allFinite() ? 1 : 0;
  if (finite == 0) return InsertStatus::kEmpty;
  // A new instant takes the slot after the newest, the oldest (or unused): its buffers are reused.
  const size_t s = joins ? newest_ : count_ == 0 ? 0 : (newest_ + 1) % slots_.size();
  Slot& slot = slots_[s];
  if (!joins) {
    slot.time_ns = f.time_ns;
    slot.world_from_vehicle = f.world_from_vehicle;
    slot.xyz_m.clear();
    slot.reflectivity.clear();
    slot.tag.clear();
    slot.head_end.clear();
  }
  // A joining frame is in the vehicle frame of its own pose: bring it into the slot's.
  const Eigen::Isometry3d slot_from_frame = slot.world_from_vehicle.inverse() * f.world_from_vehicle;
  const size_t cap = static_cast<size_t>(config_.max_points_per_frame);
  InsertStatus status = InsertStatus::kInserted;
  for (size_t i = 0; i < f.xyz_m.size(); ++i) {
    if (!f.xyz_m[i].allFinite()) continue;
    if (slot.xyz_m.size() >= cap) {
      truncated_ += 1;
      status = InsertStatus::kTruncated;
      continue;
    }
    slot.xyz_m.push_back((joins ? slot_from_frame * f.xyz_m[i] : f.xyz_m[i]).cast<float>());
    slot.reflectivity.push_back(i < f.reflectivity.size() ? f.reflectivity[i] : 0);
    slot.tag.push_back(i < f.tag.size() ? f.tag[i] : 0);
    slot.head_end.push_back(i < f.head_end.size() ? f.head_end[i] : 1);
  }
  if (joins) return status == InsertStatus::kTruncated ? status : InsertStatus::kJoined;
  newest_ = s;
  count_ = std::min(count_ + 1, slots_.size());
  prune_evidence(f.time_ns);
  return status;
}

void DenseWindow::dense_map(const Eigen::Isometry3d& world_from_vehicle, int64_t time_ns, std::vector<DensePoint>& out) const {
  out.clear();
  out.reserve(points());
  const Eigen::Isometry3d now_from_world = world_from_vehicle.inverse();
  auto emit = [&](const Slot& slot, uint8_t frame_slot) {
    // Composed in double, applied in float: the relative transform is small and local.
    const Eigen::Isometry3f now_from_frame = (now_from_world * slot.world_from_vehicle).cast<float>();
    const auto age = static_cast<int32_t>(std::clamp<int64_t>(time_ns - slot.time_ns, INT32_MIN, INT32_MAX));
    for (size_t i = 0; i < slot.xyz_m.size(); ++i) {
      out.push_back({now_from_frame * slot.xyz_m[i], age, slot.reflectivity[i], slot.tag[i], slot.head_end[i], frame_slot});
    }
  };
  for (size_t k = 0; k < count_; ++k) emit(slot_at(k), static_cast<uint8_t>(k));
  for (const Slot& batch : evidence_) emit(batch, kEvidenceSlot);
}

}  // namespace tg::densify
