#pragma once

/// @file
/// When a planner must stop: a termination condition object (as OMPL's PlannerTerminationCondition), made of
/// a wall-clock budget, an optional budget of collision checks (deterministic: the same query stops at the
/// same point on any machine) and an optional cancellation flag.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <limits>

namespace stap::motion {

class TerminationCondition {
 public:
  using Clock = std::chrono::steady_clock;

  /// Never terminates by itself.
  TerminationCondition() : start_(Clock::now()) {}

  /// Terminates `seconds` after construction (infinity: never).
  static TerminationCondition after(double seconds) {
    TerminationCondition c;
    c.seconds_ = seconds;
    return c;
  }

  /// Also terminates once `checks` collision checks have been spent (≤ 0: no such budget).
  TerminationCondition& max_checks(std::int64_t checks) {
    max_checks_ = checks;
    return *this;
  }
  /// Also terminates once `*flag` is true. The flag must outlive the condition.
  TerminationCondition& cancel_on(const std::atomic<bool>* flag) {
    cancel_ = flag;
    return *this;
  }

  double time_limit() const { return seconds_; }
  std::int64_t check_limit() const { return max_checks_; }

  /// Seconds since construction.
  double elapsed() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }
  /// Seconds left of the time budget (infinity when there is none), never negative.
  double remaining() const {
    const double left = seconds_ - elapsed();
    return left > 0.0 ? left : 0.0;
  }

  /// True when any budget is spent (`checks_spent`: collision checks used so far) or cancellation was asked.
  bool reached(std::int64_t checks_spent = 0) const {
    if (cancel_ != nullptr && cancel_->load(std::memory_order_relaxed)) return true;
    if (max_checks_ > 0 && checks_spent >= max_checks_) return true;
    return seconds_ < std::numeric_limits<double>::infinity() && elapsed() >= seconds_;
  }
  /// Which budget ended it (for messages): "cancelled", "check budget", "time budget" or "".
  const char* reason(std::int64_t checks_spent = 0) const {
    if (cancel_ != nullptr && cancel_->load(std::memory_order_relaxed)) return "cancelled";
    if (max_checks_ > 0 && checks_spent >= max_checks_) return "check budget";
    if (seconds_ < std::numeric_limits<double>::infinity() && elapsed() >= seconds_) return "time budget";
    return "";
  }

 private:
  Clock::time_point start_;
  double seconds_ = std::numeric_limits<double>::infinity();
  std::int64_t max_checks_ = 0;
  const std::atomic<bool>* cancel_ = nullptr;
};

}  // namespace stap::motion
