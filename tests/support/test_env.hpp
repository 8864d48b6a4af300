// Where tests find things: the built tools, the source tree, the shared real data.
#pragma once

#include <string>

namespace tg::test {

std::string bin(const std::string& tool);            // build/<preset>/bin/<tool>
std::string source(const std::string& relative);     // <repo>/<relative>
// <TG_SHARED_DATA>/<relative>; TG_SHARED_DATA in the environment overrides the configured path.
std::string shared_data(const std::string& relative);
bool exists(const std::string& path);
// A fresh empty directory under the system temp dir, removed by nobody (tests may inspect it).
std::string temp_dir(const std::string& prefix);

}  // namespace tg::test

// Skips the current test (GTEST_SKIP) with the path it looked for when shared data is absent.
#define TG_REQUIRE_SHARED_DATA(path)                                                                 \
  do {                                                                                               \
    if (!::tg::test::exists(path)) GTEST_SKIP() << "real data not found at " << (path)              \
                                                << " (set TG_SHARED_DATA; see ../shared/data/PROVENANCE.md)"; \
  } while (0)
