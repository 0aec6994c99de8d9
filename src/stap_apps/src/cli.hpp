#pragma once

// Small command-line helpers shared by the stap_apps programs.

#include <cstdint>
#include <functional>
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

/// The frame of a subcommand `what` ("stap_sim run"): `--help` or `-h` among `args` prints `usage` (status 0);
/// otherwise runs `body`. A UsageError prints its message and the usage, a stap::ConfigError its message (both
/// status 2), any other exception its message (status 1).
int run_guarded(const char* what, const char* usage, const std::vector<std::string>& args,
                const std::function<int()>& body);

/// A subcommand of a program: its arguments are everything after the subcommand name. Returns the exit
/// status (0 success, 1 failure, 2 bad usage).
struct Command {
  const char* name;
  const char* summary;
  int (*run)(const std::vector<std::string>& args);
};

/// The main of a program made of subcommands: `program <command> [options]`, `program --help` lists the
/// commands. Returns the command's exit status, or 2 for a missing or unknown command.
int run_subcommand(const char* program, const std::vector<Command>& commands, int argc, char** argv);

}  // namespace stap::apps
