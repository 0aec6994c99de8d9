#pragma once

/// @file
/// Executing a skeleton (reference §6, run_closed_loop_planning): closed loop by default — plan the
/// remaining skeleton from the observed state, execute only its first action, observe, re-plan — stopping at
/// the first failed step; open loop executes the first plan as it is (the oracle's mode).

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "stap_core/task_simulator.hpp"
#include "stap_planning/planner.hpp"

namespace stap::planning {

struct ExecutionOptions {
  bool closed_loop = true;
  /// Limits of every planning call (0: none).
  double plan_time_limit_s = 0.0;
  long long plan_sample_budget = 0;
  std::uint64_t seed = 0;  ///< step t plans with seed + t
};

struct ExecutedStep {
  SkeletonStep call;
  ActionVector action = ActionVector::Zero();
  double predicted_q = 0.0;   ///< the planner's Q of this action where it was chosen
  double q_std = 0.0;
  double reward = 0.0;
  std::string failure_reason;
  std::string failure_message;
  double planning_time_s = 0.0;  ///< the plan that chose this action (0 in open loop after the first step)
  PlanStatus plan_status = PlanStatus::kSolved;
};

struct EpisodeResult {
  std::vector<ExecutedStep> steps;  ///< executed steps, up to and including the first failure
  PlanResult first_plan;            ///< the first full plan (its time is "planning time" of the evaluation)
  int skeleton_length = 0;
  bool cancelled = false;
  std::vector<WorldSnapshot> states;  ///< the start and the state after every executed step

  /// Every step of the skeleton succeeded.
  bool success() const;
  /// Σ rewards / skeleton length (the steps never reached count as 0).
  double subgoal_completion() const;
  /// ∏ predicted Q of the executed steps (the reference's closed-loop predicted success).
  double predicted_success() const;
};

using StepCallback = std::function<void(const ExecutedStep&)>;

/// Plans and executes `skeleton` from the simulator's current state (`signatures` validate it; the planner
/// brings its own models).
/// @throws stap::InvalidArgumentError for an invalid skeleton (make_planning_problem), before anything moves.
EpisodeResult execute_skeleton(TaskSimulator& simulator, const SkillSignatures& signatures, Planner& planner,
                               const std::vector<SkeletonStep>& skeleton, const ExecutionOptions& options,
                               const std::atomic<bool>* cancel = nullptr, const ProgressCallback& progress = {},
                               const StepCallback& on_step = {});

}  // namespace stap::planning
