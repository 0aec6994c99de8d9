#pragma once

/// @file
/// When a planner must stop, as an object (the OMPL pattern): a sample budget, a wall-clock limit and a
/// cancel flag, any combination. Planners poll it between iterations and between rollout batches.

#include <atomic>
#include <chrono>
#include <limits>
#include <string>

namespace stap::planning {

class PlanningTermination {
 public:
  using Clock = std::chrono::steady_clock;

  /// Never stops by itself (the planner's own iteration count ends it).
  PlanningTermination() : start_(Clock::now()) {}

  /// Stop once `seconds` have passed since construction. @throws stap::InvalidArgumentError unless > 0.
  PlanningTermination& time_limit(double seconds);
  /// Stop once this many samples (plans scored) have been spent. @throws stap::InvalidArgumentError unless > 0.
  PlanningTermination& sample_budget(long long samples);
  /// Stop when `*flag` becomes true (borrowed; it must outlive the planning call).
  PlanningTermination& cancel_flag(const std::atomic<bool>* flag);

  bool cancelled() const { return cancel_ != nullptr && cancel_->load(std::memory_order_relaxed); }
  bool time_exceeded() const;
  bool budget_exhausted(long long samples_spent) const { return samples_spent >= sample_budget_; }
  /// Any of the three.
  bool reached(long long samples_spent) const {
    return cancelled() || budget_exhausted(samples_spent) || time_exceeded();
  }
  double elapsed_s() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }
  double time_limit_s() const { return time_limit_s_; }
  /// The sample budget; the largest long long when none was set.
  long long sample_budget() const { return sample_budget_; }
  bool has_sample_budget() const { return sample_budget_ != std::numeric_limits<long long>::max(); }

 private:
  Clock::time_point start_;
  double time_limit_s_ = std::numeric_limits<double>::infinity();
  long long sample_budget_ = std::numeric_limits<long long>::max();
  const std::atomic<bool>* cancel_ = nullptr;
};

}  // namespace stap::planning
