#include "firmware/lidar/pcap/pcap_replay_source.hpp"

#include <algorithm>
#include <thread>

#include "common/clock.hpp"

namespace tg::lidar {

PcapReplaySource::PcapReplaySource(std::string decoder_name, std::function<std::unique_ptr<PacketDecoder>()> make_decoder,
                                   PcapReplayConfig config)
    : decoder_name_(std::move(decoder_name)), make_decoder_(std::move(make_decoder)), config_(std::move(config)) {
  open();
}

void PcapReplaySource::open() {
  reader_ = std::make_unique<pcap::PcapReader>(pcap::PcapReader::open(config_.file));
  if (decoder_) {
    const auto c = decoder_->counters();
    previous_passes_.packets += c.packets;
    previous_passes_.lost += c.lost;
    previous_passes_.reordered += c.reordered;
    previous_passes_.malformed += c.malformed;
    previous_passes_.frames += c.frames;
    previous_passes_.mismatched += c.mismatched;
    previous_passes_.clock_steps += c.clock_steps;
  }
  decoder_ = make_decoder_();
  ports_ = decoder_->ports();
  first_capture_ns_ = -1;
  at_end_ = false;
  held_.reset();
}

std::optional<LidarFrame> PcapReplaySource::next_frame(int timeout_ms) {
  const int64_t end = clock::monotonic_ns() + static_cast<int64_t>(timeout_ms) * clock::kNsPerMs;
  while (queue_.empty() && !finished_) {
    if (at_end_) {
      if (config_.at_end == PcapReplayConfig::AtEnd::kLoop) {
        ++loops_;
        open();
        continue;
      }
      if (config_.at_end == PcapReplayConfig::AtEnd::kExit) {
        finished_ = true;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(std::min(timeout_ms, 100)));
      return std::nullopt;
    }
    if (!held_) {
      held_ = reader_->next();
      if (!held_) {
        decoder_->flush(ready_);
        at_end_ = true;
      } else if (std::find(ports_.begin(), ports_.end(), held_->dst_port) == ports_.end()) {
        ++skipped_;  // IMU of another decoder, other traffic in the capture
        held_.reset();
        continue;
      }
    }
    if (held_) {
      const int64_t now = clock::monotonic_ns();
      if (first_capture_ns_ < 0) {
        first_capture_ns_ = held_->capture_ns;
        replay_start_monotonic_ns_ = now;
      }
      if (config_.pace == PcapReplayConfig::Pace::kRecorded) {
        const auto due = replay_start_monotonic_ns_ +
                         static_cast<int64_t>(static_cast<double>(held_->capture_ns - first_capture_ns_) / config_.speed);
        if (due > now) {
          if (due >= end) {
            std::this_thread::sleep_for(std::chrono::nanoseconds(std::max<int64_t>(0, end - now)));
            break;
          }
          std::this_thread::sleep_for(std::chrono::nanoseconds(due - now));
        }
      }
      const int64_t arrival = config_.stamps == PcapReplayConfig::Stamps::kRecorded ? held_->capture_ns : clock::now_ns();
      decoder_->add(held_->dst_port, held_->payload, arrival, ready_);
      held_.reset();
    }
    for (auto& f : ready_) queue_.push_back(std::move(f));
    ready_.clear();
    if (clock::monotonic_ns() >= end) break;
  }
  if (queue_.empty()) return std::nullopt;
  LidarFrame f = std::move(queue_.front());
  queue_.pop_front();
  return f;
}

SourceCounters PcapReplaySource::counters() const {
  SourceCounters c = decoder_->counters();
  c.packets += previous_passes_.packets;
  c.lost += previous_passes_.lost;
  c.reordered += previous_passes_.reordered;
  c.malformed += previous_passes_.malformed + reader_->counters().malformed;
  c.frames += previous_passes_.frames;
  c.mismatched += previous_passes_.mismatched;
  c.clock_steps += previous_passes_.clock_steps;
  c.restarts = loops_;
  return c;
}

}  // namespace tg::lidar
