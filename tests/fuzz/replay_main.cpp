// Runs a fuzz target over files (or every file of directories) without libFuzzer, so that the
// regular build exercises each target on its corpus: `fuzz_x_replay <file|dir>...`.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

int main(int argc, char** argv) {
  size_t runs = 0;
  auto run = [&](const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    LLVMFuzzerTestOneInput(bytes.data(), bytes.size());
    ++runs;
  };
  for (int i = 1; i < argc; ++i) {
    const std::filesystem::path p(argv[i]);
    if (std::filesystem::is_directory(p)) {
      for (const auto& e : std::filesystem::recursive_directory_iterator(p))
        if (e.is_regular_file()) run(e.path());
    } else if (std::filesystem::exists(p)) {
      run(p);
    }
  }
  static const uint8_t empty = 0;
  LLVMFuzzerTestOneInput(&empty, 0);
  if (runs == 0) {
    // The seeds of some targets are made from the real captures (TG_SHARED_DATA): without them there
    // is nothing to replay but the empty input, which is not a test of the decoder.
    std::printf("skipped: no seed inputs in");
    for (int i = 1; i < argc; ++i) std::printf(" %s", argv[i]);
    std::printf(" (made by fuzz_seeds from the real captures under TG_SHARED_DATA: absent?)\n");
    return 77;
  }
  std::printf("replayed %zu inputs\n", runs);
  return 0;
}
