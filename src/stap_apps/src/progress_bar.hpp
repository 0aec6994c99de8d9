#pragma once

// A one-line progress display for long jobs on stderr: a bar, counts, rate, ETA and a short status text.
// On a terminal the line is redrawn in place (at most every `min_interval` seconds); otherwise (a log file
// under nohup) a full line is printed at most every `log_interval` seconds, so logs stay readable.

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

namespace stap::apps {

/// "1:02:03", "4:05" or "--:--" for a negative/non-finite time.
std::string format_duration(double seconds);

class ProgressBar {
 public:
  explicit ProgressBar(std::FILE* out = stderr, double min_interval = 0.2, double log_interval = 30.0);

  /// Shows `done` of `total` in phase `label`, `rate` units per second (ETA from it) and `status`.
  /// Draws at once when the label changes or `force` is set (e.g. the end).
  void update(const std::string& label, std::int64_t done, std::int64_t total, double rate,
              const std::string& status, bool force = false);
  /// Ends the current line (terminal mode).
  void finish();

 private:
  std::FILE* out_;
  bool terminal_;
  double min_interval_, log_interval_;
  std::chrono::steady_clock::time_point last_ = {};
  bool drawn_ = false;
  std::string label_;
};

}  // namespace stap::apps
