#pragma once

#include <chrono>
#include <map>
#include <mutex>
#include <optional>
#include <string>

namespace stap::dds {

/// The services of the graph whose server a client of one participant saw leave (it died, or shut down) and
/// that no server has come back for. Shared by the clients of the participant: a
/// client made after the death (the executive makes its clients per solve) learns from it that waiting the
/// whole call timeout for discovery is pointless, and answers UNAVAILABLE instead. Thread-safe.
class LostServers {
 public:
  using Clock = std::chrono::steady_clock;

  /// Records that `service` has no live server since now (the first loss is kept).
  void lost(const std::string& service) {
    std::lock_guard<std::mutex> lock(mutex_);
    lost_.emplace(service, Clock::now());
  }
  /// A server of `service` matched: it is back.
  void found(const std::string& service) {
    std::lock_guard<std::mutex> lock(mutex_);
    lost_.erase(service);
  }
  /// When `service` lost its server; nothing when it has not (or is back).
  std::optional<Clock::time_point> lost_since(const std::string& service) const {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto found = lost_.find(service);
    if (found == lost_.end()) return std::nullopt;
    return found->second;
  }

 private:
  mutable std::mutex mutex_;
  std::map<std::string, Clock::time_point> lost_;
};

}  // namespace stap::dds
