#pragma once

/// @file
/// The sampling planners of reference §6: shooting and the cross-entropy method, each initialised at random
/// or from the policy, over any PlanScorer (learned models or, for the oracle, the simulator); and greedy,
/// the deterministic policy itself.

#include <memory>
#include <string>

#include "stap_core/config.hpp"
#include "stap_planning/plan_scorer.hpp"
#include "stap_planning/planner.hpp"

namespace stap::planning {

struct ShootingConfig {
  std::string init = "random";  ///< "random": uniform in [−1, 1]⁴; "policy": N(policy plan, sigma), clamped
  long long samples = 10000;
  double sigma = 0.3;
  bool scale_samples_by_horizon = false;  ///< samples × 4T, as the reference
  ObjectiveConfig objective;

  template <class Archive>
  void serialize(Archive& a) {
    using stap::config::Range;
    a.field("init", init, "where samples come from", stap::config::Choices{"random", "policy"});
    a.field("samples", samples, "plans sampled", Range{1, 1e9});
    a.field("sigma", sigma, "std of the policy samples (normalised units)", Range{0.0, 10.0});
    a.field("scale_samples_by_horizon", scale_samples_by_horizon, "multiply samples by 4T (the reference)");
    a.field("objective", objective, "what plans are ranked by");
  }
};

struct CemConfig {
  std::string init = "policy";  ///< "policy": mean = the policy plan; "random": mean = one uniform plan
  long long samples = 1000;      ///< per iteration
  int iterations = 10;
  int elites = 10;
  bool keep_elites = true;       ///< the previous elites join the next population
  double initial_sigma = 0.3;
  double sigma_floor = 1e-4;
  double momentum = 0.0;         ///< μ ← momentum·μ + (1 − momentum)·mean(elites)
  double population_decay = 1.0; ///< samples × decay^iteration
  bool scale_samples_by_horizon = false;
  ObjectiveConfig objective;

  template <class Archive>
  void serialize(Archive& a) {
    using stap::config::Range;
    a.field("init", init, "initial mean", stap::config::Choices{"random", "policy"});
    a.field("samples", samples, "samples per iteration", Range{2, 1e9});
    a.field("iterations", iterations, "iterations", Range{1, 1000});
    a.field("elites", elites, "elites per iteration", Range{1, 100000});
    a.field("keep_elites", keep_elites, "carry the elites into the next population");
    a.field("initial_sigma", initial_sigma, "initial std (normalised units)", Range{0.0, 10.0});
    a.field("sigma_floor", sigma_floor, "smallest std", Range{0.0, 1.0});
    a.field("momentum", momentum, "weight of the old mean", Range{0.0, 1.0});
    a.field("population_decay", population_decay, "population shrink per iteration", Range{0.01, 1.0});
    a.field("scale_samples_by_horizon", scale_samples_by_horizon, "multiply samples by 4T (the reference)");
    a.field("objective", objective, "what plans are ranked by");
  }
};

/// What shooting and CEM share: their method name, the models (borrowed; used for the policy plan of init
/// "policy" and, without a scorer of its own, for scoring) and the scorer.
class SamplingPlanner : public Planner {
 public:
  std::string name() const override { return name_; }

 protected:
  /// @param scorer nullptr: a ModelScorer with `objective`.
  SamplingPlanner(std::string name, SkillModels& models, const ObjectiveConfig& objective,
                  std::unique_ptr<PlanScorer> scorer);

  std::string name_;
  SkillModels& models_;
  std::unique_ptr<PlanScorer> scorer_;
};

class ShootingPlanner : public SamplingPlanner {
 public:
  ShootingPlanner(std::string name, SkillModels& models, ShootingConfig config, std::unique_ptr<PlanScorer> scorer = {});
  PlanResult plan(const PlanningProblem& problem, const PlanningTermination& termination, std::uint64_t seed,
                  const ProgressCallback& progress = {}) override;

 private:
  ShootingConfig config_;
};

class CemPlanner : public SamplingPlanner {
 public:
  /// @throws stap::InvalidArgumentError if elites ≥ samples.
  CemPlanner(std::string name, SkillModels& models, CemConfig config, std::unique_ptr<PlanScorer> scorer = {});
  PlanResult plan(const PlanningProblem& problem, const PlanningTermination& termination, std::uint64_t seed,
                  const ProgressCallback& progress = {}) override;

 private:
  CemConfig config_;
};

/// The deterministic policy along the learned rollout: no search. In closed loop this is the reference's
/// greedy baseline (its predicted success is reported, where the reference plots 0).
class GreedyPlanner : public Planner {
 public:
  explicit GreedyPlanner(SkillModels& models) : models_(models) {}
  std::string name() const override { return "greedy"; }
  PlanResult plan(const PlanningProblem& problem, const PlanningTermination& termination, std::uint64_t seed,
                  const ProgressCallback& progress = {}) override;

 private:
  SkillModels& models_;
};

}  // namespace stap::planning
