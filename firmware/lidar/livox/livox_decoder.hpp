// The Livox PacketDecoder: point packets -> frames of frame_period on PTP time. Each firing's time is
// the packet stamp + its index x the firing interval (1 / 240 kHz for Horizon and Avia); the stamp is
// mapped to PTP per its type (ptp: PTP ns; pps_gps: UTC; pps: sub-second phase, whole seconds from
// arrival; none: free-running, mapped by arrival). Frames are cut at multiples of frame_period of PTP
// time, so the frames of every head line up. Counted: malformed packets (length, version, type),
// packets lost (gaps in the stamps) and reordered (stamps going back), late points (for a frame
// already released), noise dropped (tags), zero points, time-stamp types other than configured,
// clock steps. IMU samples (data type 6, IMU port) are counted and kept as the latest sample.
#pragma once

#include <deque>
#include <optional>
#include <string>

#include "firmware/lidar/livox/point_packet.hpp"
#include "firmware/lidar/packet_decoder.hpp"
#include "firmware/time/clock_mapper.hpp"

namespace tg::lidar::livox {

struct LivoxDecoderConfig {
  uint16_t data_port = 56001;
  uint16_t imu_port = 56002;
  int64_t frame_period_ns = 100'000'000;
  double firing_rate_hz = 240'000;
  int drop_noise_at_or_above = 1;  // drop points whose noise confidence is 1 (high); 2 also drops moderate ... 0 keeps all
  std::optional<TimestampType> expected_timestamp;  // nullopt: accept what the device sends
  int64_t tai_minus_utc_ns = 37'000'000'000;
};

struct LivoxExtraCounters {
  int64_t imu_samples = 0;
  int64_t noise_dropped = 0;
  int64_t late_points = 0;
  int64_t zero_points = 0;
  TimestampType last_timestamp_type = TimestampType::kNone;
  ImuSample last_imu;
  int64_t last_imu_ns = 0;
};

class LivoxDecoder final : public PacketDecoder {
 public:
  explicit LivoxDecoder(LivoxDecoderConfig config = {});
  std::vector<uint16_t> ports() const override { return {config_.data_port, config_.imu_port}; }
  void add(uint16_t port, std::span<const uint8_t> payload, int64_t arrival_ptp_ns, std::vector<LidarFrame>& out) override;
  void flush(std::vector<LidarFrame>& out) override;
  SourceCounters counters() const override;
  const LivoxExtraCounters& extra() const { return extra_; }
  // The device restarted (reconnected): forget the stream position and clock so that its new time
  // base is not taken for loss or a step.
  void reset_stream();

 private:
  int64_t to_ptp(TimestampType type, int64_t device_ns, int64_t arrival_ptp_ns);
  void release(std::vector<LidarFrame>& out);
  void restart_clock();
  void problem(int64_t SourceCounters::*field, std::string text, int64_t n = 1);

  LivoxDecoderConfig config_;
  SourceCounters counters_;
  LivoxExtraCounters extra_;
  timing::ClockMapper free_clock_, ptp_clock_;
  std::optional<TimestampType> stream_type_;
  int64_t interval_ns_;
  bool have_last_ = false;
  int64_t last_device_ns_ = 0;
  int64_t last_end_device_ns_ = 0;  // stamp + groups * interval of the newest packet
  std::deque<int64_t> missing_;     // stamps of packets counted lost, so that a late arrival is uncounted
  // Frames are cut on the device clock through the offset seen when the stream (re)started, so that
  // the mapping's refinements (a packet with less delay) move no point into another frame.
  std::optional<int64_t> cut_offset_ns_;
  int64_t steps_at_cut_ = 0;
  int64_t frame_index_ = INT64_MIN;
  int64_t released_up_to_ = INT64_MIN;
  LidarFrame current_;
  std::vector<int64_t> point_ns_;
  PointPacketHeader header_;
  std::vector<RawPoint> points_;
};

}  // namespace tg::lidar::livox
