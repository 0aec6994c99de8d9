#include "stap_planning/termination.hpp"

#include <cmath>

#include "stap_core/errors.hpp"

namespace stap::planning {

PlanningTermination& PlanningTermination::time_limit(double seconds) {
  if (!(seconds > 0.0)) throw InvalidArgumentError("time limit must be > 0 s, got " + std::to_string(seconds));
  time_limit_s_ = seconds;
  return *this;
}

PlanningTermination& PlanningTermination::sample_budget(long long samples) {
  if (samples < 1) throw InvalidArgumentError("sample budget must be ≥ 1, got " + std::to_string(samples));
  sample_budget_ = samples;
  return *this;
}

PlanningTermination& PlanningTermination::cancel_flag(const std::atomic<bool>* flag) {
  cancel_ = flag;
  return *this;
}

bool PlanningTermination::time_exceeded() const {
  return std::isfinite(time_limit_s_) && elapsed_s() >= time_limit_s_;
}

}  // namespace stap::planning
