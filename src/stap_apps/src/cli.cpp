#include "cli.hpp"

#include <algorithm>
#include <cctype>
#include <iostream>
#include <string>
#include <vector>

#include "stap_core/errors.hpp"

namespace stap::apps {
namespace {

bool all_digits(const std::string& s) {
  if (s.empty() || s.size() > 18) return false;
  for (char c : s) {
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  }
  return true;
}

}  // namespace

SeedRange parse_seed_range(const std::string& text) {
  const std::size_t colon = text.find(':');
  const std::string a = text.substr(0, colon);
  const std::string b = colon == std::string::npos ? std::string() : text.substr(colon + 1);
  if (!all_digits(a) || (colon != std::string::npos && !all_digits(b))) {
    throw UsageError("--seeds: expected A:B (seeds A to B-1) or N, got '" + text + "'");
  }
  SeedRange r;
  r.first = std::stoull(a);
  r.last = colon == std::string::npos ? r.first + 1 : std::stoull(b);
  if (r.last <= r.first) throw UsageError("--seeds: the range '" + text + "' is empty (need A < B)");
  return r;
}

long parse_count(const std::string& option, const std::string& text) {
  if (!all_digits(text)) throw UsageError(option + ": expected a non-negative integer, got '" + text + "'");
  return std::stol(text);
}

const std::string& option_value(const std::vector<std::string>& args, std::size_t& i) {
  if (i + 1 >= args.size()) throw UsageError(args[i] + " needs a value");
  return args[++i];
}

int run_guarded(const char* what, const char* usage, const std::vector<std::string>& args,
                const std::function<int()>& body) {
  for (const std::string& a : args) {
    if (a == "--help" || a == "-h") {
      std::cout << usage;
      return 0;
    }
  }
  try {
    return body();
  } catch (const UsageError& e) {
    std::cerr << what << ": " << e.what() << "\n\n" << usage;
    return 2;
  } catch (const ConfigError& e) {
    std::cerr << what << ": bad configuration: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << what << ": " << e.what() << "\n";
    return 1;
  }
}

namespace {

void print_usage(std::ostream& out, const char* program, const std::vector<Command>& commands) {
  out << "usage: " << program << " <command> [options]\n\ncommands:\n";
  for (const Command& c : commands) {
    const std::size_t width = std::string(c.name).size();
    out << "  " << c.name << std::string(10 - std::min<std::size_t>(9, width), ' ') << c.summary << "\n";
  }
  out << "\n`" << program << " <command> --help` describes a command's options.\n";
}

}  // namespace

int run_subcommand(const char* program, const std::vector<Command>& commands, int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) {
    print_usage(std::cerr, program, commands);
    return 2;
  }
  if (args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    print_usage(std::cout, program, commands);
    return 0;
  }
  for (const Command& c : commands) {
    if (args[0] == c.name) return c.run(std::vector<std::string>(args.begin() + 1, args.end()));
  }
  std::cerr << program << ": unknown command '" << args[0] << "'\n\n";
  print_usage(std::cerr, program, commands);
  return 2;
}

}  // namespace stap::apps
