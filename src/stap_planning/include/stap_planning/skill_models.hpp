#pragma once

/// @file
/// What a planner asks of the learned skills: batched rollouts of action plans (or of the policy) through
/// the dynamics, scored by the critics (stap::nn::BatchedRollout's contract, rollout.hpp). Two back-ends
/// implement it: LibrarySkillModels (in-process, a SkillLibrary) and planner_server's client of
/// skill_server; the planners cannot tell them apart.

#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "stap_core/policy_state.hpp"
#include "stap_core/snapshot.hpp"
#include "stap_core/task_simulator.hpp"
#include "stap_nn/rollout.hpp"
#include "stap_nn/skill_library.hpp"

namespace stap::planning {

/// One skeleton step with its arguments resolved to observation rows.
struct PlanningStep {
  SkeletonStep call;
  std::vector<int> argument_rows;
};

/// The problem every planner solves: a start state and a skeleton whose actions are to be chosen.
struct PlanningProblem {
  /// The start, un-normalised (its object names resolve the arguments; predicted states reuse its layout).
  WorldSnapshot initial_snapshot;
  Observation initial_observation = Observation::Zero();
  int num_object_rows = 0;
  std::vector<PlanningStep> steps;

  int horizon() const { return static_cast<int>(steps.size()); }
};

/// Options of one rollout call.
struct RolloutQuery {
  int top_k = 1;
  bool uncertainty = false;     ///< fill q_std from the skills' uncertainty models
  std::uint64_t shuffle_seed = 0;  ///< order of the non-argument objects in the policy states
};

/// The skills' argument signatures: what a skeleton is checked against.
class SkillSignatures {
 public:
  virtual ~SkillSignatures();
  /// Signature of `skill` (argument types and count). @throws stap::NotFoundError naming the known skills.
  virtual const nn::SkillSignature& signature(const std::string& skill) const = 0;
};

/// The table domain's signatures (nn::table_skill_signatures()).
class TableSkillSignatures : public SkillSignatures {
 public:
  const nn::SkillSignature& signature(const std::string& skill) const override;
};

class SkillModels : public SkillSignatures {
 public:
  /// Whether rollout() can fill q_std for every skill of `problem`.
  virtual bool has_uncertainty(const PlanningProblem& problem) const = 0;
  /// The uncertainty model behind q_std for `problem`'s skills, by nn::library_uncertainty_names() ("none"
  /// when one of them has none): what method_uncertainty() is checked against, so that a method is never
  /// served another model's std under its name.
  virtual std::string uncertainty_model(const PlanningProblem& problem) const = 0;
  /// The largest batch one rollout() call accepts.
  virtual Eigen::Index max_batch() const = 0;
  /// The normalisation the models expect (for predicted states).
  virtual const NormalizationTable& normalization() const = 0;

  /// Rolls out `batch` plans: `actions` [T, B, 4] row-major (row t·B + b) in [−1, 1], or null for the
  /// deterministic policy. Fills `result` as nn::BatchedRollout::run does (best_states in normalised scene
  /// order).
  /// @throws stap::InvalidArgumentError for batch outside 1..max_batch(); a back-end's own errors (e.g.
  ///         stap::UnavailableError-like std::runtime_error when a server does not answer).
  virtual void rollout(const PlanningProblem& problem, Eigen::Index batch, const float* actions,
                       const RolloutQuery& query, nn::RolloutResult& result) = 0;
};

/// Builds a PlanningProblem, validating the skeleton against `signatures`.
/// @throws stap::InvalidArgumentError for an empty skeleton, an unknown skill, a wrong argument count, an
///         argument that names no object of `snapshot` or repeats one; the message names the step.
PlanningProblem make_planning_problem(const WorldSnapshot& snapshot, const std::vector<SkeletonStep>& skeleton,
                                      const SkillSignatures& signatures);

/// The normalised start state in scene row order (what a rollout starts from).
StateVector normalized_initial_state(const PlanningProblem& problem, const NormalizationTable& table);

/// Un-normalises predicted state `row` of `result.best_states` into an observation of the problem's scene.
Observation predicted_observation(const PlanningProblem& problem, const nn::RolloutResult& result, Eigen::Index row,
                                  const NormalizationTable& table);

/// The in-process back-end over a loaded SkillLibrary (borrowed; it and the pool outlive this object).
class LibrarySkillModels : public SkillModels {
 public:
  struct Options {
    Eigen::Index max_batch = 1 << 20;
    bool shuffle_other_objects = true;  ///< as in training (DESIGN §3)
  };
  LibrarySkillModels(const nn::SkillLibrary& library, nn::ThreadPool* pool, Options options);
  LibrarySkillModels(const nn::SkillLibrary& library, nn::ThreadPool* pool);
  ~LibrarySkillModels() override;

  const nn::SkillSignature& signature(const std::string& skill) const override;
  bool has_uncertainty(const PlanningProblem& problem) const override;
  std::string uncertainty_model(const PlanningProblem& problem) const override;
  Eigen::Index max_batch() const override { return options_.max_batch; }
  const NormalizationTable& normalization() const override;
  void rollout(const PlanningProblem& problem, Eigen::Index batch, const float* actions, const RolloutQuery& query,
               nn::RolloutResult& result) override;

 private:
  const nn::SkillLibrary& library_;
  Options options_;
  nn::BatchedRollout engine_;
};

}  // namespace stap::planning
