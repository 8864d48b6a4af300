#include "firmware/lidar/livox/livox_decoder.hpp"

#include <tg/lidar_chunk.hpp>

#include <algorithm>
#include <cmath>

namespace tg::lidar::livox {
namespace {

timing::ClockMapperConfig clock(timing::DeviceClock kind, int64_t tai_minus_utc) {
  timing::ClockMapperConfig c;
  c.clock = kind;
  c.tai_minus_utc_ns = tai_minus_utc;
  c.window_samples = 2000;  // 0.8 s of packets at 2500 packets/s
  return c;
}

int64_t floor_div(int64_t a, int64_t b) { return a / b - ((a % b != 0) && ((a < 0) != (b < 0))); }

}  // namespace

LivoxDecoder::LivoxDecoder(LivoxDecoderConfig config)
    : config_(config),
      free_clock_(clock(timing::DeviceClock::kFree, config.tai_minus_utc_ns)),
      ptp_clock_(clock(timing::DeviceClock::kPtp, config.tai_minus_utc_ns)),
      interval_ns_(static_cast<int64_t>(std::llround(1e9 / config.firing_rate_hz))) {}

void LivoxDecoder::problem(int64_t SourceCounters::*field, std::string text, int64_t n) {
  counters_.*field += n;
  counters_.last_problem = std::move(text);
}

void LivoxDecoder::restart_clock() {
  // The device's own clock jumped: learn its offset afresh rather than wait for the mapper to confirm.
  free_clock_ = timing::ClockMapper(clock(timing::DeviceClock::kFree, config_.tai_minus_utc_ns));
  cut_offset_ns_.reset();
  missing_.clear();
}

void LivoxDecoder::reset_stream() {
  have_last_ = false;
  cut_offset_ns_.reset();
  missing_.clear();
  stream_type_.reset();
  free_clock_ = timing::ClockMapper(clock(timing::DeviceClock::kFree, config_.tai_minus_utc_ns));
}

int64_t LivoxDecoder::to_ptp(TimestampType type, int64_t device_ns, int64_t arrival) {
  switch (type) {
    case TimestampType::kPtp: return ptp_clock_.map(device_ns, arrival);
    case TimestampType::kPpsGps: {
      // Already UTC, the timescale of the PTP-disciplined system clock; watch it against arrival.
      const bool off = std::llabs(arrival - device_ns) > 1'000'000'000;
      if (off && counters_.clock_steps == 0) problem(&SourceCounters::mismatched, "PPS+GPS time stamps more than 1 s from PTP time", 0);
      return device_ns;
    }
    case TimestampType::kPps: {
      // The device counts ns with its second boundaries on the PPS edges; the whole seconds it counts
      // are its own. Take the phase, and the second nearest to the arrival.
      const int64_t phase = device_ns % 1'000'000'000;
      return phase + std::llround(static_cast<double>(arrival - phase) / 1e9) * 1'000'000'000;
    }
    default: return free_clock_.map(device_ns, arrival);
  }
}

void LivoxDecoder::add(uint16_t port, std::span<const uint8_t> payload, int64_t arrival, std::vector<LidarFrame>& out) {
  if (port != config_.data_port && port != config_.imu_port) return;
  ++counters_.packets;
  ImuSample imu;
  const PointPacketError err = parse_point_packet(payload, header_, points_, &imu);
  if (err != PointPacketError::kNone) {
    problem(&SourceCounters::malformed, std::string("point packet of ") + std::to_string(payload.size()) + " B: " + describe(err));
    return;
  }
  int64_t device_ns = 0;
  if (!timestamp_ns(header_, device_ns)) {
    problem(&SourceCounters::malformed, "point packet with an impossible time stamp");
    return;
  }
  const TimestampType type = header_.timestamp_type;
  extra_.last_timestamp_type = type;
  if (config_.expected_timestamp && type != *config_.expected_timestamp) {
    problem(&SourceCounters::mismatched, "time stamp type " + std::to_string(static_cast<int>(type)) + ", configured " +
                                             std::to_string(static_cast<int>(*config_.expected_timestamp)));
  }
  if (header_.data_type == DataType::kImu) {
    ++extra_.imu_samples;
    extra_.last_imu = imu;
    extra_.last_imu_ns = to_ptp(type, device_ns, arrival);
    return;
  }
  if (stream_type_ && *stream_type_ != type) {
    // Sync source changed (PTP lost, PPS appeared): the time base jumps; not loss.
    problem(&SourceCounters::clock_steps, "time stamp type changed to " + std::to_string(static_cast<int>(type)));
    have_last_ = false;
    cut_offset_ns_.reset();
  }
  stream_type_ = type;

  // Loss and order from the device's own stamps: a full packet covers groups x interval.
  const int64_t groups = static_cast<int64_t>(points_.empty() ? 0 : points_.back().group + 1);
  const int64_t packet_span = groups * interval_ns_;
  if (have_last_) {
    const int64_t gap = device_ns - last_end_device_ns_;
    if (device_ns < last_device_ns_) {
      if (last_device_ns_ - device_ns > 10 * config_.frame_period_ns) {
        problem(&SourceCounters::clock_steps, "device clock went back " + std::to_string((last_device_ns_ - device_ns) / 1'000'000) + " ms");
        restart_clock();
      } else {
        problem(&SourceCounters::reordered, "point packet out of order");
        // It may be one that a gap had counted as lost.
        const auto it = std::find_if(missing_.begin(), missing_.end(),
                                     [&](int64_t m) { return std::llabs(m - device_ns) < packet_span / 2 + 1; });
        if (it != missing_.end()) {
          missing_.erase(it);
          --counters_.lost;
        }
      }
    } else if (packet_span > 0 && gap > packet_span / 2) {
      if (gap > 10 * config_.frame_period_ns) {
        problem(&SourceCounters::clock_steps, "device clock jumped " + std::to_string(gap / 1'000'000) + " ms");
        restart_clock();
      } else {
        const int64_t missing = (gap + packet_span / 2) / packet_span;
        problem(&SourceCounters::lost, std::to_string(missing) + " point packet(s) missing", missing);
        for (int64_t m = 0; m < missing && m < 64; ++m) missing_.push_back(last_end_device_ns_ + m * packet_span);
        while (missing_.size() > 256) missing_.pop_front();
      }
    }
  }
  if (!have_last_ || device_ns >= last_device_ns_ || !cut_offset_ns_) {
    last_device_ns_ = device_ns;
    last_end_device_ns_ = device_ns + packet_span;
  }
  have_last_ = true;

  const int64_t packet_ptp = to_ptp(type, device_ns, arrival);
  const int64_t steps = free_clock_.steps() + ptp_clock_.steps() + counters_.clock_steps;
  if (!cut_offset_ns_ || steps != steps_at_cut_) {
    cut_offset_ns_ = packet_ptp - device_ns;
    steps_at_cut_ = steps;
  }
  bool late = false;
  for (const RawPoint& p : points_) {
    if (p.x_m == 0 && p.y_m == 0 && p.z_m == 0) {
      ++extra_.zero_points;  // no return
      continue;
    }
    if (config_.drop_noise_at_or_above > 0) {
      const int s = spatial_noise(p.tag), i = intensity_noise(p.tag);
      if ((s != 0 && s <= config_.drop_noise_at_or_above) || (i != 0 && i <= config_.drop_noise_at_or_above)) {
        ++extra_.noise_dropped;
        continue;
      }
    }
    const int64_t t = packet_ptp + p.group * interval_ns_;
    const int64_t k = floor_div(device_ns + *cut_offset_ns_ + p.group * interval_ns_, config_.frame_period_ns);
    if (k <= released_up_to_) {
      ++extra_.late_points;
      late = true;
      continue;
    }
    if (frame_index_ != INT64_MIN && k > frame_index_) release(out);
    if (frame_index_ == INT64_MIN) frame_index_ = k;
    if (k < frame_index_) {  // reordered into the previous, still-open frame: impossible with one open frame
      ++extra_.late_points;
      late = true;
      continue;
    }
    current_.points.push_back({p.x_m, p.y_m, p.z_m, p.reflectivity,
                               p.return_index > 0 ? static_cast<uint8_t>(tg::lidar_chunk::TAG_SECOND_RETURN)
                                                  : static_cast<uint8_t>(tg::lidar_chunk::TAG_NORMAL),
                               0});
    point_ns_.push_back(t);
  }
  if (late) problem(&SourceCounters::reordered, "points of a frame already released", 0);
}

void LivoxDecoder::release(std::vector<LidarFrame>& out) {
  if (frame_index_ == INT64_MIN) return;
  released_up_to_ = frame_index_;
  frame_index_ = INT64_MIN;
  if (current_.points.empty()) return;
  const int64_t start = *std::min_element(point_ns_.begin(), point_ns_.end());
  current_.start_ns = start;
  current_.duration_ns = static_cast<int32_t>(config_.frame_period_ns);
  for (size_t i = 0; i < current_.points.size(); ++i) current_.points[i].time_offset_ns = static_cast<int32_t>(point_ns_[i] - start);
  ++counters_.frames;
  out.push_back(std::move(current_));
  current_ = LidarFrame{};
  point_ns_.clear();
}

void LivoxDecoder::flush(std::vector<LidarFrame>& out) { release(out); }

SourceCounters LivoxDecoder::counters() const {
  SourceCounters c = counters_;
  c.clock_steps += free_clock_.steps() + ptp_clock_.steps();
  return c;
}

}  // namespace tg::lidar::livox
