#include "firmware/lidar/ouster/frame_assembler.hpp"

#include <tg/lidar_chunk.hpp>

#include <algorithm>
#include <limits>

namespace tg::lidar::ouster {
namespace {

// A frame id this far behind the current one is a late packet; further, a restart of the sensor.
constexpr int kLateWindowFrames = 4;
constexpr int kMaxFrameGap = 64;

}  // namespace

FrameAssembler::FrameAssembler(Metadata meta) : meta_(std::move(meta)), lut_(meta_) {
  have_column_.assign(static_cast<size_t>(meta_.columns_per_frame), 0);
  column_ts_.assign(static_cast<size_t>(meta_.columns_per_frame), 0);
}

void FrameAssembler::problem(int64_t SourceCounters::*field, std::string text) {
  ++(counters_.*field);
  counters_.last_problem = std::move(text);
}

void FrameAssembler::start_frame(uint16_t frame_id) {
  active_ = true;
  frame_id_ = frame_id;
  columns_received_ = 0;
  last_measurement_id_ = -1;
  first_measurement_id_ = -1;
  std::fill(have_column_.begin(), have_column_.end(), 0);
  points_.clear();
  point_column_.clear();
}

void FrameAssembler::add(std::span<const uint8_t> packet, std::vector<SensorFrame>& out) {
  ++counters_.packets;
  const PacketError err = parse_packet(meta_, packet, view_);
  if (err != PacketError::kNone) {
    problem(&SourceCounters::malformed, describe(err, meta_, packet.size()));
    return;
  }
  if (meta_.profile != Profile::kLegacy) {
    if (meta_.initialization_id != 0 && view_.initialization_id != meta_.initialization_id) {
      problem(&SourceCounters::mismatched, "packets of sensor initialisation " + std::to_string(view_.initialization_id) +
                                               ", the metadata is of " + std::to_string(meta_.initialization_id));
    }
    if (last_init_id_ != 0 && view_.initialization_id != last_init_id_) {
      // The sensor re-initialised: whatever was in progress belongs to the old run.
      if (active_) release(out);
      have_last_ = false;
      first_frame_ = true;
      problem(&SourceCounters::restarts, "sensor re-initialised (initialization_id " + std::to_string(view_.initialization_id) + ")");
    }
    last_init_id_ = view_.initialization_id;
  }

  const uint16_t fid = view_.frame_id;
  if (active_ && fid != frame_id_) {
    const int behind = static_cast<uint16_t>(frame_id_ - fid);
    if (behind > 0 && behind <= kLateWindowFrames) {
      problem(&SourceCounters::reordered, "late packet of frame " + std::to_string(fid));
      return;
    }
    release(out);
  }
  if (!active_) {
    if (have_last_) {
      const int behind = static_cast<uint16_t>(last_released_ - fid);
      if (behind >= 0 && behind <= kLateWindowFrames) {
        problem(&SourceCounters::reordered, "late packet of released frame " + std::to_string(fid));
        return;
      }
      const int ahead = static_cast<uint16_t>(fid - last_released_);
      if (ahead > 1 && ahead <= kMaxFrameGap) {
        problem(&SourceCounters::lost, std::to_string(ahead - 1) + " whole frame(s) missing before frame " + std::to_string(fid));
        counters_.lost += static_cast<int64_t>(ahead - 1) * meta_.packets_per_frame() - 1;  // problem() counted one
      } else if (ahead > kMaxFrameGap) {
        problem(&SourceCounters::restarts, "frame id jumped from " + std::to_string(last_released_) + " to " + std::to_string(fid));
        first_frame_ = true;
      }
    }
    start_frame(fid);
  }

  bool out_of_order = false;
  for (int c = 0; c < view_.column_count; ++c) {
    const ColumnView& col = view_.columns[static_cast<size_t>(c)];
    if (!col.valid) continue;  // the sensor did not measure it (e.g. outside an azimuth window): not data
    const int mid = col.measurement_id;
    if (mid >= meta_.columns_per_frame) {
      problem(&SourceCounters::malformed, "measurement id " + std::to_string(mid) + " beyond " +
                                              std::to_string(meta_.columns_per_frame) + " columns");
      continue;
    }
    if (!meta_.in_window(mid)) {
      problem(&SourceCounters::mismatched, "column " + std::to_string(mid) + " outside the metadata's column window");
      continue;
    }
    if (have_column_[static_cast<size_t>(mid)]) {
      problem(&SourceCounters::reordered, "column " + std::to_string(mid) + " received twice");
      continue;
    }
    out_of_order = out_of_order || mid < last_measurement_id_;
    last_measurement_id_ = std::max(last_measurement_id_, mid);
    if (first_measurement_id_ < 0 || mid < first_measurement_id_) first_measurement_id_ = mid;
    have_column_[static_cast<size_t>(mid)] = 1;
    column_ts_[static_cast<size_t>(mid)] = col.timestamp_ns;
    ++columns_received_;
    for (int b = 0; b < meta_.pixels_per_column; ++b) {
      const Pixel px = read_pixel(meta_, packet, col, b);
      if (px.range_mm != 0) {
        const Eigen::Vector3f p = lut_.point_m(mid, b, px.range_mm);
        points_.push_back({p.x(), p.y(), p.z(), static_cast<uint8_t>(std::min<uint16_t>(px.reflectivity, 255)),
                           tg::lidar_chunk::TAG_NORMAL, 0});
        point_column_.push_back(static_cast<uint16_t>(mid));
      }
      if (px.range2_mm != 0) {
        const Eigen::Vector3f p = lut_.point_m(mid, b, px.range2_mm);
        points_.push_back({p.x(), p.y(), p.z(), static_cast<uint8_t>(std::min<uint16_t>(px.reflectivity2, 255)),
                           tg::lidar_chunk::TAG_SECOND_RETURN, 0});
        point_column_.push_back(static_cast<uint16_t>(mid));
      }
    }
  }
  if (out_of_order) ++counters_.reordered;
  if (columns_received_ >= meta_.columns_in_window()) release(out);
}

void FrameAssembler::flush(std::vector<SensorFrame>& out) {
  if (active_) release(out);
}

void FrameAssembler::release(std::vector<SensorFrame>& out) {
  active_ = false;
  have_last_ = true;
  last_released_ = frame_id_;
  if (columns_received_ == 0) return;  // only invalid columns: nothing to deliver
  int expected = meta_.columns_in_window();
  if (first_frame_ && meta_.column_first <= meta_.column_last && first_measurement_id_ > meta_.column_first) {
    expected -= first_measurement_id_ - meta_.column_first;  // joined this rotation part-way
  }
  first_frame_ = false;
  const int missing = std::max(0, expected - columns_received_);
  if (missing > 0) {
    problem(&SourceCounters::lost, "frame " + std::to_string(frame_id_) + ": " + std::to_string(missing) + " columns missing");
    counters_.lost += (missing + meta_.columns_per_packet - 1) / meta_.columns_per_packet - 1;
  }
  uint64_t start = std::numeric_limits<uint64_t>::max();
  for (int c = 0; c < meta_.columns_per_frame; ++c) {
    if (have_column_[static_cast<size_t>(c)]) start = std::min(start, column_ts_[static_cast<size_t>(c)]);
  }
  SensorFrame f;
  f.frame_id = frame_id_;
  f.columns_received = columns_received_;
  f.columns_expected = expected;
  f.frame.start_ns = static_cast<int64_t>(start & 0x7fffffffffffffffULL);
  f.frame.duration_ns = static_cast<int32_t>(1e9 / meta_.frame_rate_hz);
  for (size_t i = 0; i < points_.size(); ++i) {
    const uint64_t dt = column_ts_[point_column_[i]] - start;
    points_[i].time_offset_ns = static_cast<int32_t>(std::min<uint64_t>(dt, std::numeric_limits<int32_t>::max()));
  }
  f.frame.points = std::move(points_);
  points_ = {};
  point_column_.clear();
  ++counters_.frames;
  out.push_back(std::move(f));
}

}  // namespace tg::lidar::ouster
