#include "fuzz_support.hpp"

#include <cstdio>
#include <cstdlib>

namespace stap::fuzz {

namespace {
const bool verbose = std::getenv("STAP_FUZZ_VERBOSE") != nullptr;
}

void refused(const std::exception& error) { refused(error.what()); }

void refused(const char* reason) {
  if (verbose) std::fprintf(stderr, "refused: %s\n", reason);
}

std::vector<std::string> split_parts(std::string_view input, std::size_t max_parts) {
  std::vector<std::string> parts;
  while (parts.size() + 1 < max_parts) {
    const std::size_t at = input.find(kSeparator);
    if (at == std::string_view::npos) break;
    parts.emplace_back(input.substr(0, at));
    input.remove_prefix(at + kSeparator.size());
  }
  parts.emplace_back(input);
  return parts;
}

}  // namespace stap::fuzz
