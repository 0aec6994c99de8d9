#pragma once

/// @file
/// Choosing among the candidate skeletons of a goal (reference §4.2, eval_tamp.py): every candidate is
/// planned (greedy stops after the first), the one with the highest predicted success wins, SCOD policy CEM
/// breaks ties by lower uncertainty (the reference's lexicographic (p_success, −uncertainty)); the winner is
/// then executed without planning its first step twice. Shared by the executive and `stap_eval tamp`.

#include <string>
#include <vector>

#include "stap_planning/planner.hpp"

namespace stap::planning {

struct CandidateScore {
  bool has_plan = false;
  double predicted_success = 0.0;
  double uncertainty = 0.0;  ///< Σ_t q_std of the plan
};

/// Whether `method` plans every candidate (false for greedy: the first skeleton is taken as it is).
bool plans_every_candidate(const std::string& method);
/// Whether `method` breaks ties of predicted success by lower uncertainty (the filter methods
/// scod_policy_cem and ensemble_policy_cem).
bool breaks_ties_by_uncertainty(const std::string& method);

/// The winner's index: the highest predicted success among the candidates with a plan; equal successes go
/// to the lower uncertainty when `by_uncertainty`, else (and then) to the earlier candidate. −1 when no
/// candidate has a plan.
int choose_candidate(const std::vector<CandidateScore>& candidates, bool by_uncertainty);

/// The uncertainty of a plan: Σ_t q_std (0 without an uncertainty model).
double plan_uncertainty(const PlanResult& plan);

/// A planner whose first plan() returns a plan made before (the winning candidate's, for the same start and
/// skeleton) and whose later calls go to `inner`: closed-loop execution starts from the plan that won.
class ReusedFirstPlan : public Planner {
 public:
  ReusedFirstPlan(Planner& inner, PlanResult first) : inner_(inner), first_(std::move(first)) {}
  std::string name() const override { return inner_.name(); }
  PlanResult plan(const PlanningProblem& problem, const PlanningTermination& termination, std::uint64_t seed,
                  const ProgressCallback& progress = {}) override;

 private:
  Planner& inner_;
  PlanResult first_;
  bool used_ = false;
};

}  // namespace stap::planning
