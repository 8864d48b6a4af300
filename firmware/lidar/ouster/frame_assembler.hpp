// Assembles Ouster lidar packets into frames (one rotation, the metadata's column window). Tolerates
// what UDP does: lost packets (the frame is released with the columns it has; the missing packets are
// counted), packets out of order (placed by measurement id; counted), late packets of a frame already
// released (dropped, counted), wrong-size packets (dropped as malformed), packets of another sensor
// initialisation than the metadata (decoded, counted as mismatched), and sensor restarts (frame id
// jump or new initialisation id). Pure: bytes in, frames out; frame times stay on the sensor's clock.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "firmware/lidar/lidar_frame.hpp"
#include "firmware/lidar/lidar_source.hpp"
#include "firmware/lidar/ouster/metadata.hpp"
#include "firmware/lidar/ouster/packet.hpp"
#include "firmware/lidar/ouster/xyz_lut.hpp"

namespace tg::lidar::ouster {

struct SensorFrame {
  LidarFrame frame;              // start_ns: sensor clock of the earliest column; points in the sensor frame
  uint16_t frame_id = 0;
  int columns_received = 0;
  int columns_expected = 0;      // the column window (less the columns before the first one seen, for the first frame)
  bool complete() const { return columns_received >= columns_expected; }
};

class FrameAssembler {
 public:
  explicit FrameAssembler(Metadata meta);

  // Adds one lidar-port datagram; frames it completes are appended to out.
  void add(std::span<const uint8_t> packet, std::vector<SensorFrame>& out);
  // Releases the frame in progress (end of a capture, or the sensor went silent).
  void flush(std::vector<SensorFrame>& out);
  bool has_pending() const { return active_; }

  const SourceCounters& counters() const { return counters_; }
  const Metadata& metadata() const { return meta_; }

 private:
  void start_frame(uint16_t frame_id);
  void release(std::vector<SensorFrame>& out);
  void problem(int64_t SourceCounters::*field, std::string text);

  Metadata meta_;
  XyzLut lut_;
  SourceCounters counters_;
  PacketView view_;

  bool active_ = false;
  bool have_last_ = false;       // a frame was released since start (or restart)
  bool first_frame_ = true;      // joined mid-rotation: do not count the columns before the first as lost
  uint16_t frame_id_ = 0;
  uint16_t last_released_ = 0;
  uint32_t last_init_id_ = 0;
  int last_measurement_id_ = -1;
  int first_measurement_id_ = -1;
  int columns_received_ = 0;
  std::vector<uint8_t> have_column_;
  std::vector<uint64_t> column_ts_;
  std::vector<uint16_t> point_column_;
  std::vector<LidarPoint> points_;
};

}  // namespace tg::lidar::ouster
