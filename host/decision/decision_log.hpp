// Every decision with the inputs that led to it, as one JSON object per line (JSON lines): the motion,
// the arm's reported pose, each obstacle with its features and assessment, the holds, the command.
// A line is written for every cycle that had an obstacle, a hold, a change of command or a status
// other than ok; quiet cycles are counted in the next line instead ("quiet_cycles").
#pragma once

#include <array>
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "host/decision/decision.hpp"
#include "host/features/obstacle.hpp"

namespace tg::decision {

struct DecisionRecord {
  int64_t time_ns = 0;
  int64_t cycle = 0;
  std::string status;                           // "ok", or why the fail-safe replaced the command
  Motion motion;
  double curvature_per_m = 0;
  std::array<int32_t, 4> reported_retraction_mm{};
  int map_points = 0;
  double margin_m = 0;
  const std::vector<features::Obstacle>* obstacles = nullptr;
  const Command* command = nullptr;
};

// The JSON line (no trailing newline).
std::string to_json_line(const DecisionRecord& record);

class DecisionLog {
 public:
  // Opens (appends to) the file; throws std::runtime_error naming the path when it cannot.
  explicit DecisionLog(const std::string& path);
  // Writes the record if it is worth a line (see above); returns whether it did.
  bool write(const DecisionRecord& record);
  int64_t lines() const { return lines_; }

 private:
  std::ofstream out_;
  std::string path_;
  int64_t lines_ = 0;
  int64_t quiet_ = 0;
  std::array<int32_t, 4> last_retraction_{};
  std::string last_status_ = "ok";
};

}  // namespace tg::decision
