#include "progress_bar.hpp"

#include <unistd.h>

#include <cmath>

namespace stap::apps {

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "--:--";
  const long s = std::lround(seconds);
  char buf[32];
  if (s >= 3600) {
    std::snprintf(buf, sizeof(buf), "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  } else {
    std::snprintf(buf, sizeof(buf), "%ld:%02ld", s / 60, s % 60);
  }
  return buf;
}

ProgressBar::ProgressBar(std::FILE* out, double min_interval, double log_interval)
    : out_(out), terminal_(::isatty(::fileno(out)) != 0), min_interval_(min_interval), log_interval_(log_interval) {}

void ProgressBar::update(const std::string& label, std::int64_t done, std::int64_t total, double rate,
                         const std::string& status, bool force) {
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_).count();
  if (label != label_) {
    if (terminal_ && drawn_) std::fputc('\n', out_);  // keep the finished phase's last line
    label_ = label;
    force = true;
  }
  if (drawn_ && !force && since < (terminal_ ? min_interval_ : log_interval_)) return;
  last_ = now;
  drawn_ = true;
  constexpr int kWidth = 24;
  const double fraction = total > 0 ? std::min(1.0, static_cast<double>(done) / static_cast<double>(total)) : 1.0;
  const int filled = static_cast<int>(fraction * kWidth);
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar += std::string(static_cast<std::size_t>(kWidth - filled), '.');
  const double eta = rate > 0 ? static_cast<double>(total - done) / rate : -1.0;
  std::fprintf(out_, "%s%-7s [%s] %lld/%lld %5.1f%% %7.2f/s ETA %s  %s%s", terminal_ ? "\r\033[K" : "",
               label.c_str(), bar.c_str(), static_cast<long long>(done), static_cast<long long>(total),
               100.0 * fraction, rate, format_duration(eta).c_str(), status.c_str(), terminal_ ? "" : "\n");
  std::fflush(out_);
}

void ProgressBar::finish() {
  if (terminal_ && drawn_) std::fputc('\n', out_);
  drawn_ = false;
}

}  // namespace stap::apps
