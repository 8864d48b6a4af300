// tg-run-scenario: one scenario through the real system and the scorer, for runs too long for ctest
// (tests/scenario/run_mixed_1km.sh). Run it inside a network namespace (tests/support/in_netns.sh).
//
//   tg-run-scenario --scenario tests/scenario/mixed_1km.yaml --duration-s 370 --out DIR [--heads F1,R1]
// GCC 12 at -O2 reports a potential null dereference inside CLI11's detail::split as inlined into
// this file (a false positive in a system header's std::string); the rest of the project keeps it.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include <CLI/CLI.hpp>
#pragma GCC diagnostic pop

#include <cstdio>
#include <fstream>

#include "tests/scenario/runner.hpp"
#include "tests/support/test_env.hpp"

int main(int argc, char** argv) {
  CLI::App app{"tg-run-scenario: a scenario through the real processes, scored by tg-eval"};
  tg::scenario::RunSpec spec;
  app.add_option("--scenario", spec.scenario, "scenario file")->required();
  app.add_option("--duration-s", spec.duration_s, "simulated seconds to run")->required();
  app.add_option("--out", spec.out_dir, "directory for the run's files (default: a temporary one)");
  app.add_option("--port", spec.modbus_port, "Modbus-TCP port of the simulated arm controller");
  app.add_option("--time-scale", spec.time_scale, "run a copy of the scenario at this time scale (simulated s per wall s)");
  app.add_option("--heads", spec.heads,
                 "demo heads to run, comma-separated (default F1,F2, both end A; a run in reverse needs an end B head: F1,R1)")
      ->delimiter(',');
  CLI11_PARSE(app, argc, argv);
  for (const auto& h : spec.heads) {
    if (h.empty() || (h[0] != 'F' && h[0] != 'R') || !std::ifstream(tg::test::source("deploy/config/demo/head-" + h + ".yaml"))) {
      std::fprintf(stderr, "tg-run-scenario: --heads: '%s' is not a demo head (expected ids of deploy/config/demo/head-<id>.yaml: F1, F2, R1)\n",
                   h.c_str());
      return 2;
    }
  }
  spec.name = "run";
  const auto r = tg::scenario::run_scenario(spec);
  std::printf("%s", r.table.c_str());
  if (!r.ok) {
    std::fprintf(stderr, "tg-run-scenario: %s\n", r.why.c_str());
    return 1;
  }
  std::printf("files in %s (%.0f s wall); CPU: %s\n", r.dir.c_str(), r.wall_s, r.cpu.c_str());
  return 0;
}
