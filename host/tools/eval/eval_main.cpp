// tg-eval: scores a run of the system against its ground truth and prints the requirement table
// (requirement | measured | pass); writes it as Markdown, everything as JSON, and a PNG plot of
// detections and clearance along the chainage.
//
//   tg-eval --truth truth.jsonl --log run.lcmlog [--out-prefix results/run]
//   tg-eval --truth truth.jsonl --live-s 60        (listens to the bus, then scores)
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>

#include "common/bus.hpp"
#include "common/clock.hpp"
#include "common/process.hpp"
#include "host/tools/eval/report.hpp"
#include "host/tools/eval/run_log.hpp"
#include "proto/channels.hpp"

namespace {

using namespace tg;

int run_eval(int argc, char** argv) {
  CLI::App app{"tg-eval: score a run against its ground truth"};
  std::string truth_path, log_path, prefix, md_path, json_path, png_path, lcm_url = std::string(kDefaultLcmUrl);
  double live_s = 0;
  eval::EvalConfig cfg;
  app.add_option("--truth", truth_path, "ground-truth file written by tg-sim-truth")->required();
  auto* log_opt = app.add_option("--log", log_path, "lcm-logger file of the run (TG_OBSTACLES, TG_RISK)");
  auto* live_opt = app.add_option("--live-s", live_s, "instead of a log: listen to the bus this many seconds (or until stopped)");
  log_opt->excludes(live_opt);
  app.add_option("--lcm-url", lcm_url, "LCM URL for --live-s");
  app.add_option("--out-prefix", prefix, "write <prefix>.md, <prefix>.json and <prefix>.png");
  app.add_option("--md", md_path, "Markdown report");
  app.add_option("--json", json_path, "JSON report");
  app.add_option("--png", png_path, "PNG plot");
  app.add_option("--match-radius-m", cfg.match_radius_m, "a report this close to an obstacle's geometry is that obstacle")
      ->check(CLI::Range(0.01, 5.0));
  app.add_option("--min-reports", cfg.min_reports, "reports (cycles) it takes to call an obstacle detected")->check(CLI::Range(1, 1000));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? process::kExitOk : process::kExitConfig;
  }
  if (log_path.empty() && live_s <= 0) {
    spdlog::error("give --log FILE or --live-s SECONDS");
    return process::kExitConfig;
  }
  if (!prefix.empty()) {
    if (md_path.empty()) md_path = prefix + ".md";
    if (json_path.empty()) json_path = prefix + ".json";
    if (png_path.empty()) png_path = prefix + ".png";
  }

  eval::SystemRun run;
  if (!log_path.empty()) {
    eval::LogCounts counts;
    try {
      run = eval::read_lcm_log(log_path, &counts);
    } catch (const std::exception& e) {
      spdlog::error("{}", e.what());
      return process::kExitConfig;
    }
    spdlog::info("log {}: {} events, {} obstacle lists, {} risk decisions, {} undecodable", log_path, counts.events, counts.lists,
                 counts.risks, counts.undecodable);
  } else {
    Bus bus(lcm_url);
    bus.subscribe<tg::obstacle_list>(channel::kObstacles, [&](const std::string&, const tg::obstacle_list& l, int64_t) { run.lists.push_back(l); });
    bus.subscribe<tg::risk_decision>(channel::kRisk, [&](const std::string&, const tg::risk_decision& r, int64_t) { run.risks.push_back(r); });
    const int64_t end = clock::monotonic_ns() + static_cast<int64_t>(live_s * 1e9);
    while (!process::stop_requested() && clock::monotonic_ns() < end) bus.handle(20);
    spdlog::info("live: {} obstacle lists, {} risk decisions", run.lists.size(), run.risks.size());
  }
  eval::TruthRecord truth;
  try {
    truth = eval::read_truth_file(truth_path);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return process::kExitConfig;
  }
  if (!truth.ended) spdlog::warn("the truth file has no end line: tg-sim-truth may not have stopped cleanly");

  const eval::Score score = eval::score(truth, run, cfg);
  std::fputs(eval::table_text(score).c_str(), stdout);
  if (!md_path.empty()) std::ofstream(md_path) << eval::markdown(score);
  if (!json_path.empty()) std::ofstream(json_path) << eval::to_json(score).dump(2) << "\n";
  if (!png_path.empty()) {
    std::string error;
    if (!eval::write_plot(score, truth, png_path, error)) {
      spdlog::error("{}", error);
      return process::kExitFailure;
    }
  }
  return process::kExitOk;
}

}  // namespace

int main(int argc, char** argv) { return tg::process::run("tg-eval", argc, argv, run_eval); }
