// The scorer's output: the requirement table (requirement | measured | pass) as text for the
// terminal and as Markdown, everything as JSON, and a PNG plot of detections and clearance along
// the chainage.
#pragma once

#include <nlohmann/json_fwd.hpp>

#include <string>

#include "host/tools/eval/scorer.hpp"

namespace tg::eval {

std::string table_text(const Score& s);
std::string markdown(const Score& s);
nlohmann::json to_json(const Score& s);
// Draws the plot; returns false (and says why in error) when the image cannot be written.
bool write_plot(const Score& s, const TruthRecord& truth, const std::string& png_path, std::string& error);

}  // namespace tg::eval
