#include "tests/support/demo_heads.hpp"

#include <fstream>

#include "tests/support/test_env.hpp"

namespace tg::test {

void add_heads_option(CLI::App& app, std::vector<std::string>& heads) {
  app.add_option("--heads", heads,
                 "demo heads, comma-separated (default F1,F2, both end A; a run in reverse needs an end B head: F1,R1)")
      ->delimiter(',');
}

std::optional<std::string> demo_heads_problem(const std::vector<std::string>& heads) {
  if (heads.empty()) return std::string("--heads: no head given (expected ids of deploy/config/demo/head-<id>.yaml: F1, F2, R1)");
  for (const auto& h : heads) {
    if (h.empty() || (h[0] != 'F' && h[0] != 'R') || !std::ifstream(source("deploy/config/demo/head-" + h + ".yaml"))) {
      return "--heads: '" + h + "' is not a demo head (expected ids of deploy/config/demo/head-<id>.yaml: F1, F2, R1)";
    }
  }
  return std::nullopt;
}

}  // namespace tg::test
