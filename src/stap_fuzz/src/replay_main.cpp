// The replay driver of the normal (non-sanitizer) build: runs every file named on the command line, or found
// in a directory named there, through the target once, in a sorted order. A crash or an escaping exception
// ends the process (so ctest reports the test failed); otherwise it prints how many inputs ran and passes.
// Without libFuzzer this is how CI replays the committed seed and regression corpora.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "fuzz_support.hpp"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s FILE_OR_DIRECTORY...\n", argv[0]);
    return 2;
  }
  std::vector<fs::path> files;
  for (int i = 1; i < argc; ++i) {
    const fs::path path = argv[i];
    if (fs::is_directory(path)) {
      for (const auto& entry : fs::recursive_directory_iterator(path)) {
        if (entry.is_regular_file() && entry.path().filename().string().front() != '.') files.push_back(entry.path());
      }
    } else if (fs::is_regular_file(path)) {
      files.push_back(path);
    } else if (fs::exists(path)) {
      std::fprintf(stderr, "%s: neither a file nor a directory\n", path.c_str());
      return 2;
    }  // a missing directory holds no inputs: regressions/<target>/ appears with the first crash
  }
  std::sort(files.begin(), files.end());
  // Runs one file through the target; returns the seconds it took.
  const auto run = [](const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto start = std::chrono::steady_clock::now();
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  // One untimed run first: targets load their models and configs on the first input, which is set-up, not
  // the cost of an input.
  if (!files.empty()) run(files.front());
  double slowest = 0;
  std::string slowest_name;
  for (const auto& file : files) {
    const double seconds = run(file);
    if (seconds > slowest) {
      slowest = seconds;
      slowest_name = file.filename().string();
    }
  }
  std::printf("%zu inputs replayed, slowest %.1f ms (%s)\n", files.size(), slowest * 1e3, slowest_name.c_str());
  return files.empty() ? 1 : 0;
}
