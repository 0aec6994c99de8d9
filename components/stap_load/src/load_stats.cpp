#include "stap_load/load_stats.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace stap_load {

double quantile(std::vector<double> values, double q) {
  if (values.empty()) throw std::invalid_argument("quantile of no values");
  if (!(q >= 0 && q <= 1)) throw std::invalid_argument("quantile " + std::to_string(q) + " is outside [0, 1]");
  std::sort(values.begin(), values.end());
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(values.size())));
  return values[rank == 0 ? 0 : rank - 1];
}

std::int64_t resident_kib_from_status(const std::string& status_text) {
  std::istringstream lines(status_text);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.rfind("VmRSS:", 0) != 0) continue;
    std::istringstream fields(line.substr(6));
    std::int64_t kib = -1;
    std::string unit;
    if (fields >> kib >> unit && kib >= 0 && unit == "kB") return kib;
    throw std::runtime_error("malformed VmRSS line: '" + line + "'");
  }
  throw std::runtime_error("no VmRSS line (a kernel thread, or a zombie)");
}

std::int64_t resident_kib(int pid) {
  const std::string path = "/proc/" + std::to_string(pid) + "/status";
  std::ifstream file(path);
  if (!file) throw std::runtime_error("cannot read " + path + " (no such process?)");
  std::stringstream text;
  text << file.rdbuf();
  try {
    return resident_kib_from_status(text.str());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

std::uint64_t Tally::unexpected() const {
  return static_cast<std::uint64_t>(std::count_if(outcomes.begin(), outcomes.end(), [](const Outcome& o) {
    return o.status != "STATUS_OK" && !o.queue_full;
  }));
}

std::map<std::string, std::uint64_t> Tally::by_status() const {
  std::map<std::string, std::uint64_t> counts;
  for (const Outcome& o : outcomes) ++counts[o.queue_full ? o.status + " (queue full)" : o.status];
  return counts;
}

bool Tally::exactly_one_reply_each() const { return sent == outcomes.size() && unexpected() == 0; }

}  // namespace stap_load
