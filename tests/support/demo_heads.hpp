// The demo heads a test tool simulates or runs (deploy/config/demo/head-<id>.yaml): one option,
// --heads F1,R1, for tg-risk-study and tg-run-scenario alike.
#pragma once

// GCC 12 at -O2 reports a potential null dereference inside CLI11's detail::split (which the
// delimiter uses) as inlined into a tool (a false positive in a system header's std::string); the
// rest of the project keeps the warning.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include <CLI/CLI.hpp>
#pragma GCC diagnostic pop

#include <optional>
#include <string>
#include <vector>

namespace tg::test {

// Adds --heads (comma-separated ids) filling heads; what heads holds beforehand is the default.
void add_heads_option(CLI::App& app, std::vector<std::string>& heads);
// Why these ids cannot be used ("'X' is not a demo head (expected ...)"), or nothing.
std::optional<std::string> demo_heads_problem(const std::vector<std::string>& heads);

}  // namespace tg::test
