#include "stap_planning/planner.hpp"

namespace stap::planning {

Planner::~Planner() = default;

const char* asString(PlanStatus status) {
  switch (status) {
    case PlanStatus::kSolved: return "solved";
    case PlanStatus::kTimeLimit: return "time_limit";
    case PlanStatus::kCancelled: return "cancelled";
    case PlanStatus::kFailed: return "failed";
  }
  return "unknown";
}

}  // namespace stap::planning
