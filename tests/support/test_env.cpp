#include "tests/support/test_env.hpp"

#include <sys/stat.h>

#include <cstdlib>
#include <filesystem>
#include <random>

namespace tg::test {

std::string bin(const std::string& tool) { return std::string(TG_BIN_DIR) + "/" + tool; }
std::string source(const std::string& relative) { return std::string(TG_SOURCE_DIR) + "/" + relative; }

std::string shared_data(const std::string& relative) {
  const char* env = std::getenv("TG_SHARED_DATA");
  return std::string(env && *env ? env : TG_SHARED_DATA) + "/" + relative;
}

bool exists(const std::string& path) {
  struct stat st {};
  return stat(path.c_str(), &st) == 0;
}

std::string temp_dir(const std::string& prefix) {
  std::random_device rd;
  const auto base = std::filesystem::temp_directory_path();
  for (;;) {
    auto p = base / (prefix + "-" + std::to_string(rd()));
    if (std::filesystem::create_directory(p)) return p.string();
  }
}

}  // namespace tg::test
