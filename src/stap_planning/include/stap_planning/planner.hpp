#pragma once

/// @file
/// The one interface of every STAP planner (DESIGN §6): given a PlanningProblem, choose the 4-D action of
/// every skeleton step so as to maximise the objective (by default the product of the skills' clipped
/// Q-values along the learned-dynamics rollout, in log space).

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "stap_nn/mlp.hpp"
#include "stap_planning/skill_models.hpp"
#include "stap_planning/termination.hpp"

namespace stap::planning {

enum class PlanStatus {
  kSolved,       ///< the planner ran to its own end (all iterations or samples)
  kTimeLimit,    ///< stopped by the time limit or the sample budget; the best plan so far is returned
  kCancelled,    ///< stopped by the cancel flag; the best plan so far (possibly none) is returned
  kFailed,       ///< no plan (e.g. stopped before the first batch was scored)
};

/// "solved", "time_limit", "cancelled", "failed".
const char* asString(PlanStatus status);

struct PlanResult {
  PlanStatus status = PlanStatus::kFailed;
  nn::MatrixF actions;                 ///< [T, 4], normalised, in [−1, 1]
  double log_objective = -1e30;        ///< the planner's objective of that plan (log space)
  double predicted_success = 0.0;      ///< ∏ₜ clamp(min-Q) along the learned rollout (exp of Σ log)
  std::vector<double> q_mean;          ///< [T] per-step Q (mean of the uncertainty model where used)
  std::vector<double> q_std;           ///< [T] per-step std (0 without an uncertainty model)
  std::vector<Observation> predicted_states;  ///< [T + 1] ŝ_0 … ŝ_T, un-normalised
  double planning_time_s = 0.0;
  long long samples = 0;               ///< plans scored
  int iterations = 0;

  bool has_plan() const { return actions.rows() > 0; }
};

/// Reported after every iteration (CEM) or batch (shooting).
struct PlanProgress {
  int iteration = 0;
  long long samples = 0;
  double best_predicted_success = 0.0;
  double elapsed_s = 0.0;
  /// CEM: mean objective (log space) of this iteration's elites; shooting: the batch's best.
  double elite_mean_log_objective = 0.0;
};
using ProgressCallback = std::function<void(const PlanProgress&)>;

class Planner {
 public:
  virtual ~Planner();
  /// The method name, e.g. "policy_cem".
  virtual std::string name() const = 0;
  /// Plans `problem` with random draws from `seed` (a seed and a problem give the same plan).
  /// @throws stap::InvalidArgumentError for an empty problem; the models' errors.
  virtual PlanResult plan(const PlanningProblem& problem, const PlanningTermination& termination, std::uint64_t seed,
                          const ProgressCallback& progress = {}) = 0;
};

}  // namespace stap::planning
