#pragma once

// Small command-line helpers shared by the stap_apps programs.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace stap::apps {

/// Bad command-line usage: the program prints the message and the usage, and exits with status 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A half-open range of seeds [first, last).
struct SeedRange {
  std::uint64_t first = 0;
  std::uint64_t last = 0;
  std::uint64_t size() const { return last - first; }
};

/// Parses "A:B" (seeds A … B−1) or "N" (seed N alone). @throws UsageError.
SeedRange parse_seed_range(const std::string& text);

/// Parses a non-negative integer option value. @throws UsageError naming the option.
long parse_count(const std::string& option, const std::string& text);

/// Takes the value of option `args[i]` (advancing i). @throws UsageError when it is missing.
const std::string& option_value(const std::vector<std::string>& args, std::size_t& i);

}  // namespace stap::apps
