#include "cli.hpp"

#include <cctype>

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

}  // namespace stap::apps
