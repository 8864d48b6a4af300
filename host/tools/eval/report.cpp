#include "host/tools/eval/report.hpp"

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <sstream>

namespace tg::eval {
namespace {

// A number with a fixed count of decimals ("-" when there is none), optionally signed and suffixed.
std::string num(double v, int decimals, bool sign = false, const char* suffix = "") {
  if (std::isnan(v)) return "-";
  std::ostringstream o;
  if (sign) o << std::showpos;
  o << std::fixed << std::setprecision(decimals) << v << suffix;
  return o.str();
}

nlohmann::json maybe(double v) { return std::isnan(v) ? nlohmann::json(nullptr) : nlohmann::json(v); }

cv::Scalar class_colour(int8_t c) {  // BGR
  switch (c) {
    case 1: return {0, 140, 255};    // raised object: orange
    case 2: return {180, 0, 180};    // cable: purple
    case 3: return {0, 150, 0};      // anchor section: green
    case 4: return {200, 100, 0};    // catenary frame: blue
    case 5: return {0, 120, 140};    // cross-section change: olive
    default: return {128, 128, 128};
  }
}

}  // namespace

std::string table_text(const Score& s) {
  size_t w0 = 11, w1 = 8;
  for (const auto& r : s.rows) w0 = std::max(w0, r.requirement.size()), w1 = std::max(w1, r.measured.size());
  std::ostringstream o;
  auto line = [&](const std::string& a, const std::string& b, const std::string& c) {
    o << a << std::string(w0 - a.size(), ' ') << " | " << b << std::string(w1 - b.size(), ' ') << " | " << c << "\n";
  };
  o << "scenario '" << s.scenario << "': " << num(s.km, 3) << " km (chainage " << num(s.chainage_from_m, 1) << " -> "
    << num(s.chainage_to_m, 1) << " m) in " << num(s.duration_s, 1) << " s simulated, " << s.cycles << " host cycles, "
    << s.obstacles.size() << " obstacles entered the zone\n";
  line("requirement", "measured", "pass");
  o << std::string(w0, '-') << "-|-" << std::string(w1, '-') << "-|-----\n";
  for (const auto& r : s.rows) line(r.requirement, r.measured, r.pass);
  return o.str();
}

std::string markdown(const Score& s) {
  std::ostringstream o;
  o << "# Scenario `" << s.scenario << "`\n\n"
    << num(s.km, 3) << " km (chainage " << num(s.chainage_from_m, 1) << " to " << num(s.chainage_to_m, 1) << " m), "
    << num(s.duration_s, 1) << " s simulated, " << s.cycles << " host cycles, " << s.obstacles.size()
    << " obstacles entered the 3-20 m zone.\n\n| requirement | measured | pass |\n|---|---|---|\n";
  for (const auto& r : s.rows) o << "| " << r.requirement << " | " << r.measured << " | " << r.pass << " |\n";
  o << "\n## Obstacles\n\n| id | class | chainage m | width mm | proud mm | working clearance mm | expected | detected at m | warned at m | "
       "delay s | position err cm | size err cm | volume err % | clearance err cm | class ok | clearance passing mm |\n"
    << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& b : s.obstacles) {
    const std::string expected = b.expected_warning ? "warn" : b.expected_detection ? "detect" : "-";
    o << "| " << b.id << " | " << b.kind << " | " << num(b.chainage_m, 2) << " | " << num(b.width_m * 1e3, 0) << " | "
      << num(b.protrusion_m * 1e3, 0) << " | " << num(b.clearance_working_m * 1e3, 0) << " | " << expected << " | "
      << (b.detected ? num(b.first_detection_m, 1) : std::string("missed")) << " | "
      << (b.warned ? num(b.first_warning_m, 1) : std::string("-")) << " | " << num(b.warning_delay_s, 2) << " | "
      << num(b.position_error_m * 100, 1) << " | " << num(b.size_error_m * 100, 1) << " | " << num(b.volume_error * 100, 0, true, "")
      << " | " << num(b.clearance_error_m * 100, 1, true, "") << " | " << num(b.class_accuracy * 100, 0, false, "%") << " | "
      << num(b.min_clearance_arm_m * 1e3, 0) << " |\n";
  }
  o << "\n## False detections (reports at NOTICE or above matching no obstacle)\n\n";
  if (s.false_detections.empty()) o << "none\n";
  else {
    o << "| chainage m | time s | reports | highest risk |\n|---|---|---|---|\n";
    for (const auto& f : s.false_detections) o << "| " << num(f.chainage_m, 2) << " | " << num(f.t_s, 1) << " | " << f.reports << " | " << int(f.max_risk) << " |\n";
  }
  return o.str();
}

nlohmann::json to_json(const Score& s) {
  nlohmann::json j;
  j["scenario"] = s.scenario;
  j["km"] = s.km;
  j["cycles"] = s.cycles;
  j["duration_s"] = s.duration_s;
  j["chainage_m"] = {s.chainage_from_m, s.chainage_to_m};
  j["false_alarms"] = s.false_alarms;
  j["false_alarms_per_km"] = maybe(s.km > 0 ? s.false_alarms / s.km : NAN);
  j["false_detections_per_km"] = maybe(s.km > 0 ? static_cast<double>(s.false_detections.size()) / s.km : NAN);
  for (const auto& r : s.rows) j["requirements"].push_back({{"requirement", r.requirement}, {"measured", r.measured}, {"pass", r.pass}});
  j["obstacles"] = nlohmann::json::array();
  for (const auto& b : s.obstacles) {
    j["obstacles"].push_back({{"id", b.id},
                              {"kind", b.kind},
                              {"chainage_m", b.chainage_m},
                              {"width_m", b.width_m},
                              {"protrusion_m", b.protrusion_m},
                              {"volume_m3", b.volume_m3},
                              {"clearance_working_m", b.clearance_working_m},
                              {"in_detection_width", b.in_detection_width},
                              {"compact", b.compact},
                              {"expected_detection", b.expected_detection},
                              {"expected_warning", b.expected_warning},
                              {"reports", b.reports},
                              {"detected", b.detected},
                              {"first_detection_m", maybe(b.first_detection_m)},
                              {"warned", b.warned},
                              {"first_warning_m", maybe(b.first_warning_m)},
                              {"warning_delay_s", maybe(b.warning_delay_s)},
                              {"position_error_m", maybe(b.position_error_m)},
                              {"size_error_m", maybe(b.size_error_m)},
                              {"volume_error", maybe(b.volume_error)},
                              {"clearance_error_m", maybe(b.clearance_error_m)},
                              {"class_accuracy", maybe(b.class_accuracy)},
                              {"min_clearance_arm_m", maybe(b.min_clearance_arm_m)}});
  }
  j["reports"] = nlohmann::json::array();
  for (const auto& p : s.points) {
    j["reports"].push_back({{"t_s", p.t_s}, {"track_m", {p.track_m.x(), p.track_m.y(), p.track_m.z()}}, {"distance_ahead_m", p.distance_ahead_m},
                            {"clearance_m", p.clearance_m}, {"risk", p.risk}, {"matched", p.matched}, {"nearest_id", p.nearest_id},
                            {"nearest_m", maybe(p.nearest_id ? p.nearest_m : NAN)}});
  }
  j["false_detections"] = nlohmann::json::array();
  for (const auto& f : s.false_detections)
    j["false_detections"].push_back({{"chainage_m", f.chainage_m}, {"t_s", f.t_s}, {"reports", f.reports}, {"max_risk", f.max_risk}});
  return j;
}

bool write_plot(const Score& s, const TruthRecord& truth, const std::string& path, std::string& error) {
  const int width = 1600, height = 1000, left = 90, right = 30;
  cv::Mat img(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  double s0 = std::min(s.chainage_from_m, s.chainage_to_m), s1 = std::max(s.chainage_from_m, s.chainage_to_m);
  for (const auto& b : s.obstacles) s0 = std::min(s0, b.chainage_m - 2), s1 = std::max(s1, b.chainage_m + 2);
  if (s1 - s0 < 1) s1 = s0 + 1;
  auto xpix = [&](double ch) { return left + static_cast<int>((ch - s0) / (s1 - s0) * (width - left - right)); };
  const auto font = cv::FONT_HERSHEY_SIMPLEX;
  auto text = [&](const std::string& t, int x, int y, double scale = 0.45, cv::Scalar c = {0, 0, 0}) {
    cv::putText(img, t, {x, y}, font, scale, c, 1, cv::LINE_AA);
  };
  text("tg-eval: scenario '" + s.scenario + "' - detections and clearance along the chainage", left, 28, 0.7);

  // Panel 1: every report at (chainage, distance ahead), the zone shaded, true obstacles as lines.
  const int a0 = 60, a1 = 450;  // top, bottom
  const double dmax = 25.0;
  auto ya = [&](double d) { return a1 - static_cast<int>(std::clamp(d, 0.0, dmax) / dmax * (a1 - a0)); };
  cv::rectangle(img, {left, ya(truth.header.zone_far_m)}, {width - right, ya(truth.header.zone_near_m)}, {235, 235, 235}, cv::FILLED);
  for (const auto& b : s.obstacles) {
    const int x = xpix(b.chainage_m);
    cv::line(img, {x, a0}, {x, a1}, class_colour(b.obstacle_class), 1);
    const bool expected = b.expected_detection || b.expected_warning;
    const bool found = b.expected_warning ? b.warned : b.detected;
    if (expected && !found) {
      cv::line(img, {x - 6, a0 - 6}, {x + 6, a0 + 6}, {0, 0, 220}, 2);
      cv::line(img, {x - 6, a0 + 6}, {x + 6, a0 - 6}, {0, 0, 220}, 2);
    } else {
      cv::circle(img, {x, a0}, 5, class_colour(b.obstacle_class), expected ? cv::FILLED : 1);
    }
  }
  for (const auto& p : s.points) {
    const cv::Scalar c = !p.matched ? (p.risk >= 1 ? cv::Scalar(0, 0, 230) : cv::Scalar(190, 190, 190))
                         : p.risk >= 2 ? cv::Scalar(0, 160, 0)
                                       : cv::Scalar(200, 120, 0);
    cv::circle(img, {xpix(p.chainage_m), ya(p.distance_ahead_m)}, 2, c, cv::FILLED);
  }
  cv::rectangle(img, {left, a0}, {width - right, a1}, {0, 0, 0}, 1);
  for (int d = 0; d <= 25; d += 5) {
    cv::line(img, {left - 5, ya(d)}, {left, ya(d)}, {0, 0, 0}, 1);
    text(std::to_string(d), left - 30, ya(d) + 5);
  }
  text("distance ahead, m", 5, a0 - 10);
  text("reports: green warning, blue notice or less, red false (light grey: unmatched at risk none); top: true obstacles (filled expected, "
       "hollow not, red X missed); shaded: 3-20 m zone",
       left, a1 + 22, 0.42);

  // Panel 2: clearance (mm) along the chainage.
  const int b0 = 520, b1 = 930;
  const double cmin = -200, cmax = 300;
  auto yb = [&](double mm) { return b1 - static_cast<int>((std::clamp(mm, cmin, cmax) - cmin) / (cmax - cmin) * (b1 - b0)); };
  cv::line(img, {left, yb(0)}, {width - right, yb(0)}, {0, 0, 200}, 1);
  cv::line(img, {left, yb(truth.header.margin_m * 1e3)}, {width - right, yb(truth.header.margin_m * 1e3)}, {0, 140, 255}, 1);
  for (const auto& p : s.points)
    if (p.matched && p.distance_ahead_m >= truth.header.zone_near_m) cv::circle(img, {xpix(p.chainage_m), yb(p.clearance_m * 1e3)}, 2, {200, 120, 0}, cv::FILLED);
  std::vector<cv::Point> arm;
  for (const auto& [ch, c] : s.arm_clearance) arm.emplace_back(xpix(ch), yb(c * 1e3));
  for (size_t i = 1; i < arm.size(); ++i)
    if (std::abs(arm[i].x - arm[i - 1].x) < 20) cv::line(img, arm[i - 1], arm[i], {160, 0, 160}, 2);
  for (const auto& b : s.obstacles) {
    const int x = xpix(b.chainage_m), y = yb(b.clearance_working_m * 1e3);
    const std::vector<cv::Point> diamond{{x, y - 6}, {x + 6, y}, {x, y + 6}, {x - 6, y}};
    cv::fillConvexPoly(img, diamond, class_colour(b.obstacle_class));
  }
  cv::rectangle(img, {left, b0}, {width - right, b1}, {0, 0, 0}, 1);
  for (int mm = -200; mm <= 300; mm += 100) {
    cv::line(img, {left - 5, yb(mm)}, {left, yb(mm)}, {0, 0, 0}, 1);
    text(std::to_string(mm), left - 45, yb(mm) + 5);
  }
  text("clearance, mm", 5, b0 - 10);
  text("diamonds: true clearance at the working position; blue: reported clearance; purple: true clearance of the arm alongside; "
       "red 0, orange the 30 mm margin",
       left, b1 + 22, 0.42);
  // Chainage axis.
  double step = 1;
  for (double c : {1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 200.0, 500.0, 1000.0, 2000.0, 5000.0}) {
    step = c;
    if ((s1 - s0) / c <= 12) break;
  }
  for (double ch = std::ceil(s0 / step) * step; ch <= s1; ch += step) {
    cv::line(img, {xpix(ch), b1}, {xpix(ch), b1 + 5}, {0, 0, 0}, 1);
    text(num(ch, 0), xpix(ch) - 15, b1 + 42);
  }
  text("chainage, m", width / 2 - 40, height - 10);
  try {
    if (!cv::imwrite(path, img)) {
      error = "OpenCV could not write " + path;
      return false;
    }
  } catch (const cv::Exception& e) {
    error = e.what();
    return false;
  }
  return true;
}

}  // namespace tg::eval
