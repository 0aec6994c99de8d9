#include "stap_planning/candidates.hpp"

#include <numeric>

namespace stap::planning {

bool plans_every_candidate(const std::string& method) { return method != "greedy"; }

bool breaks_ties_by_uncertainty(const std::string& method) {
  return method == "scod_policy_cem" || method == "ensemble_policy_cem";
}

int choose_candidate(const std::vector<CandidateScore>& candidates, bool by_uncertainty) {
  int best = -1;
  for (int i = 0; i < static_cast<int>(candidates.size()); ++i) {
    const CandidateScore& c = candidates[static_cast<std::size_t>(i)];
    if (!c.has_plan) continue;
    if (best < 0) {
      best = i;
      continue;
    }
    const CandidateScore& b = candidates[static_cast<std::size_t>(best)];
    if (c.predicted_success > b.predicted_success ||
        (by_uncertainty && c.predicted_success == b.predicted_success && c.uncertainty < b.uncertainty)) {
      best = i;
    }
  }
  return best;
}

double plan_uncertainty(const PlanResult& plan) {
  return std::accumulate(plan.q_std.begin(), plan.q_std.end(), 0.0);
}

PlanResult ReusedFirstPlan::plan(const PlanningProblem& problem,
                                                 const PlanningTermination& termination,
                                                 std::uint64_t seed, const ProgressCallback& progress) {
  if (!used_) {
    used_ = true;
    return first_;
  }
  return inner_.plan(problem, termination, seed, progress);
}

}  // namespace stap::planning
