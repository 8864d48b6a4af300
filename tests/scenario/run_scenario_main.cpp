// tg-run-scenario: one scenario through the real system and the scorer, for runs too long for ctest
// (tests/scenario/run_mixed_1km.sh). Run it inside a network namespace (tests/support/in_netns.sh).
//
//   tg-run-scenario --scenario tests/scenario/mixed_1km.yaml --duration-s 370 --out DIR [--heads F1,R1]
#include "tests/support/demo_heads.hpp"  // first: it includes CLI11 (see there)

#include <cstdio>

#include "tests/scenario/runner.hpp"

int main(int argc, char** argv) {
  CLI::App app{"tg-run-scenario: a scenario through the real processes, scored by tg-eval"};
  tg::scenario::RunSpec spec;
  app.add_option("--scenario", spec.scenario, "scenario file")->required();
  app.add_option("--duration-s", spec.duration_s, "simulated seconds to run")->required();
  app.add_option("--out", spec.out_dir, "directory for the run's files (default: a temporary one)");
  app.add_option("--port", spec.modbus_port, "Modbus-TCP port of the simulated arm controller");
  app.add_option("--time-scale", spec.time_scale, "run a copy of the scenario at this time scale (simulated s per wall s)");
  tg::test::add_heads_option(app, spec.heads);
  CLI11_PARSE(app, argc, argv);
  if (const auto problem = tg::test::demo_heads_problem(spec.heads)) {
    std::fprintf(stderr, "tg-run-scenario: %s\n", problem->c_str());
    return 2;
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
