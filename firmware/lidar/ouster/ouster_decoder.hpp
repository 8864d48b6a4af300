// The Ouster PacketDecoder: FrameAssembler plus the sensor clock mapped to PTP time (a sensor in
// TIME_FROM_PTP_1588 stamps in PTP time; otherwise its clock runs free and is mapped by arrival).
#pragma once

#include <optional>

#include "firmware/lidar/ouster/frame_assembler.hpp"
#include "firmware/lidar/packet_decoder.hpp"
#include "firmware/time/clock_mapper.hpp"

namespace tg::lidar::ouster {

class OusterDecoder final : public PacketDecoder {
 public:
  // clock: nullopt chooses from the metadata's timestamp_mode.
  OusterDecoder(Metadata meta, std::optional<timing::DeviceClock> clock = std::nullopt, uint16_t lidar_port = 0);
  std::vector<uint16_t> ports() const override { return {port_}; }
  void add(uint16_t port, std::span<const uint8_t> payload, int64_t arrival_ptp_ns, std::vector<LidarFrame>& out) override;
  void flush(std::vector<LidarFrame>& out) override;
  SourceCounters counters() const override;
  const Metadata& metadata() const { return assembler_.metadata(); }

 private:
  void emit(std::vector<LidarFrame>& out);
  FrameAssembler assembler_;
  timing::ClockMapper clock_;
  uint16_t port_;
  PacketView view_;
  std::vector<SensorFrame> released_;
};

}  // namespace tg::lidar::ouster
