#pragma once

// The command-line conventions every STAP program follows, on CLI11 (https://github.com/CLIUtils/CLI11).
//
//   #include "stap_cli/cli.hpp"
//   #include "stap_cli/this_build.hpp"          // only in the file with main(): STAP_THIS_BUILD
//
//   int main(int argc, char** argv) {
//     stap::cli::Program program("stap_sim", "Scenes and tasks in the simulated cell.", STAP_THIS_BUILD);
//     Options o;                                // a plain struct; its values are the defaults
//     stap::cli::Command& run = program.subcommand("run", "execute a task's skeleton");
//     run.option("--task", o.task, "a task name or a .yaml file").required();
//     run.seed(o.seed, "scene seed");
//     run.action([&] { return run_task(o); });  // returns the exit status
//     return program.run(argc, argv);
//   }
//
// What every program then does alike:
// - `--help` (every command and subcommand) lists each option with its default and, where it has one, its range
//   or choices, then exits 0; `--version` prints "<program> <git revision> (<build type>)" and exits 0.
// - Exit status: 0 success, 1 failure (an exception from the body), 2 bad usage: an unknown option or argument,
//   a malformed or out-of-range value, a missing required option (the message names it), a UsageError or a
//   stap::ConfigError thrown by the body, or no subcommand where one is needed.
// - The shared options have one name, meaning and range everywhere: `--domain`, `--params`, `--out`, `--seed`,
//   `--seeds A:B`, `--threads`, `--quiet` (the Command methods of the same names).
// - Options of a command are also accepted after its subcommand's name (`stapctl list --domain 3`).
//
// Only src/cli.cpp includes CLI11 (its headers cost seconds per translation unit); for a CLI11 feature this
// header does not wrap, include <CLI/CLI.hpp> and use Command::app() / Option::get().

#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace stap::cli {

inline constexpr int kExitSuccess = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;

/// Bad usage found by a program body (e.g. two options that contradict each other): exit status 2, the message
/// and a pointer to --help on stderr.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What `--version` prints; STAP_THIS_BUILD (stap_cli/this_build.hpp) is the build of the program being compiled.
struct BuildInfo {
  const char* git_revision = "unknown";
  const char* build_type = "unknown";
};

/// A half-open range of seeds [first, last), written "A:B" (seeds A … B−1) or "N" (seed N alone).
struct SeedRange {
  std::uint64_t first = 0;
  std::uint64_t last = 0;
  std::uint64_t size() const { return last - first; }
};

/// Parses "A:B" or "N". @throws UsageError saying what is wrong (not digits, A ≥ B).
SeedRange parse_seed_range(const std::string& text);
/// "A:B" (or "N" for a single seed): the text parse_seed_range reads back.
std::string to_string(const SeedRange& range);

/// One option of a command, for further settings; each is checked while parsing and shown in --help.
class Option {
 public:
  /// A handle to keep in an options struct, set from the Command method's return value.
  explicit Option(CLI::Option* option = nullptr) : option_(option) {}
  /// The value must lie in [min, max] (numbers).
  Option& range(double min, double max);
  /// The value must be one of `names`.
  Option& choices(const std::vector<std::string>& names);
  Option& required();
  /// The default comes from environment variable `name` when it is set (and is checked like a given value).
  Option& env(const std::string& name);
  Option& existing_file();
  Option& existing_directory();
  /// The value text shown in --help instead of the type ("FILE", "DIR", "NAME", …).
  Option& value_name(const std::string& name);
  /// A list option also takes one value split at `separator` ("--methods greedy,policy_cem").
  Option& delimiter(char separator);
  /// Whether the option was given on the command line (or through its environment variable).
  bool given() const;
  CLI::Option* get() const { return option_; }

 private:
  CLI::Option* option_;
};

namespace detail {
struct Registry;
}

/// A command or subcommand: its options, subcommands and body.
class Command {
 public:
  Command(const Command&) = delete;
  Command& operator=(const Command&) = delete;

  /// An option ("--name" or "-n,--name"; a name without dashes is a positional argument). The variable's current
  /// value is the default shown in --help; it is overwritten only when the option is given.
  Option option(const std::string& name, std::string& value, const std::string& help);
  Option option(const std::string& name, int& value, const std::string& help);
  Option option(const std::string& name, long& value, const std::string& help);
  Option option(const std::string& name, std::uint64_t& value, const std::string& help);
  Option option(const std::string& name, double& value, const std::string& help);
  Option option(const std::string& name, std::vector<std::string>& values, const std::string& help);
  Option option(const std::string& name, std::vector<double>& values, const std::string& help);
  Option option(const std::string& name, SeedRange& value, const std::string& help);
  /// A flag: present → true.
  Option flag(const std::string& name, bool& value, const std::string& help);

  // The shared options: one name, meaning and range in every program.
  /// `--domain ID`: the DDS domain, 0–232; default $STAP_DOMAIN_ID, else the variable's value.
  Option domain(int& id);
  /// `--params FILE`: a parameter file (YAML, the ROS 2 shape); must exist.
  Option params(std::string& file);
  /// `--out DIR`: where the program writes its results.
  Option out(std::string& directory, const std::string& help);
  /// `--seed N`: the seed of a run.
  Option seed(std::uint64_t& seed, const std::string& help);
  /// `--seeds A:B`: seeds A to B−1.
  Option seeds(SeedRange& range, const std::string& help);
  /// `--threads N`: worker threads, 1–256.
  Option threads(int& n, const std::string& help);
  /// `--quiet`: no progress output.
  Option quiet(bool& quiet);

  /// A subcommand; its options follow its name on the command line.
  Command& subcommand(const std::string& name, const std::string& description);
  /// What runs when this command is the one chosen; returns the exit status.
  Command& action(std::function<int()> body);
  /// Arguments that start with `prefix` are not this command's: they are collected into `*passed`, in order,
  /// for another parser (Google Benchmark's "--benchmark_"); any other unknown argument is still refused.
  Command& pass_through(const std::string& prefix, std::vector<std::string>* passed);
  /// Text printed after the options in --help (exit statuses, examples).
  Command& footer(const std::string& text);
  /// The command's name as typed, with its parents ("stap_sim sample").
  std::string path() const;
  /// The whole command line being run: the program's name and every argument, space-separated (for records
  /// such as "the command that produced this file").
  std::string command_line() const;

  CLI::App& app() const { return *app_; }

 protected:
  Command() = default;
  CLI::App* app_ = nullptr;
  detail::Registry* registry_ = nullptr;
  friend struct detail::Registry;
};

/// The root command of a program, with --help, --version and the exit-status frame.
class Program : public Command {
 public:
  Program(const std::string& name, const std::string& description, const BuildInfo& build);
  ~Program();

  /// Parses argv and runs the chosen command's body: the program's exit status (see the top of this file).
  int run(int argc, const char* const* argv);
  /// The same for an argument list without the program name (tests).
  int run(const std::vector<std::string>& arguments);

 private:
  int run_parsed(const std::function<void()>& parse);
  std::unique_ptr<CLI::App> root_;
  std::unique_ptr<detail::Registry> owned_registry_;
};

}  // namespace stap::cli
