#pragma once

/// @file
/// What a sampling planner ranks its candidates by. The learned scorer rolls them through the skill models
/// (the STAP objective); the oracle's scorer simulates each one from the start snapshot. Shooting and CEM take
/// either, so the oracle is CEM with a different scorer.

#include <memory>
#include <vector>

#include "stap_core/task_simulator.hpp"
#include "stap_planning/objective.hpp"
#include "stap_planning/planner.hpp"
#include "stap_planning/skill_models.hpp"

namespace stap::planning {

class PlanScorer {
 public:
  virtual ~PlanScorer();
  /// The most plans one score() call takes.
  virtual Eigen::Index max_batch() const = 0;
  /// Fixes the scorer's own random draws (the learned scorer's shuffle of the other objects) for one plan.
  virtual void reseed(std::uint64_t /*seed*/) {}
  /// scores[b] for the `batch` plans of `actions` ([T, B, 4], row t·B + b); higher is better,
  /// kRemovedScore for a removed sample.
  virtual void score(const PlanningProblem& problem, Eigen::Index batch, const float* actions,
                     std::vector<double>& scores) = 0;
  /// Fills the per-plan outputs of `result` (predicted success, per-step Q and std, predicted states) for
  /// the single plan `result.actions`.
  virtual void describe(const PlanningProblem& problem, PlanResult& result) = 0;
};

/// The STAP objective through the learned models.
class ModelScorer : public PlanScorer {
 public:
  /// @throws stap::InvalidArgumentError if the objective needs uncertainty and `models` has none for
  ///         a problem (checked per problem in score()).
  ModelScorer(SkillModels& models, ObjectiveConfig objective, std::uint64_t shuffle_seed);
  Eigen::Index max_batch() const override { return models_.max_batch(); }
  void reseed(std::uint64_t seed) override { shuffle_seed_ = seed; }
  void score(const PlanningProblem& problem, Eigen::Index batch, const float* actions,
             std::vector<double>& scores) override;
  void describe(const PlanningProblem& problem, PlanResult& result) override;

 private:
  SkillModels& models_;
  ObjectiveConfig objective_;
  std::uint64_t shuffle_seed_;
  nn::RolloutResult rollout_;
  std::vector<int> scratch_;
};

/// Candidates executed in the simulator from problem.initial_snapshot (restored before each and after the
/// last): score = Σₜ log clamp(rₜ, 1e-6, 1), the steps after a failure counted as failed. The simulator is
/// left in the initial snapshot.
class SimulationScorer : public PlanScorer {
 public:
  explicit SimulationScorer(TaskSimulator& simulator) : simulator_(simulator) {}
  Eigen::Index max_batch() const override { return 64; }
  void score(const PlanningProblem& problem, Eigen::Index batch, const float* actions,
             std::vector<double>& scores) override;
  /// predicted_success is the simulated outcome (0 or 1), q_mean the simulated rewards, predicted_states the
  /// simulated observations.
  void describe(const PlanningProblem& problem, PlanResult& result) override;

 private:
  TaskSimulator& simulator_;
};

/// The deterministic policy plan of `problem` through the learned dynamics ([T, 4]).
nn::MatrixF policy_plan(SkillModels& models, const PlanningProblem& problem, std::uint64_t shuffle_seed);

}  // namespace stap::planning
