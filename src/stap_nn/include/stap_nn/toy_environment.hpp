#pragma once

/// @file
/// A contextual bandit with a known optimum, for testing and demonstrating the SAC pipeline without the
/// simulator. Row 1 of the state (the skill's one argument) holds a context c ∈ [−0.5, 0.5]^C in its first C
/// features; `distractor_rows` further object rows hold random features that the reward ignores (and that
/// the policy state shuffles); the optimal action is
///   f_i(c) = amplitude · sin(π c_{i mod C} + 0.7 i),  i = 0..3,
/// and the reward is 1 iff |a_i − f_i(c)| < tolerance for every i < active_dimensions (the other action
/// components do not matter). The heuristic sampler is f(c) plus
/// N(0, heuristic_noise²) noise with probability 1 − uniform_probability, else uniform in [−1, 1]⁴.

#include <cstdint>

#include "stap_core/environment.hpp"
#include "stap_nn/random.hpp"

namespace stap::nn {

struct ToyBanditOptions {
  int context_dimension = 2;
  int distractor_rows = 2;
  int active_dimensions = 4;
  double amplitude = 0.6;
  double tolerance = 0.2;
  double heuristic_noise = 0.1;
  double uniform_probability = 0.1;
  bool shuffle_policy_state = true;
};

class ToyBanditEnvironment : public SkillEnvironment {
 public:
  explicit ToyBanditEnvironment(ToyBanditOptions options = {});

  SkillEnvironmentInfo info() const override;
  SkillObservation reset(std::uint64_t seed) override;
  ActionVector sample_heuristic_action() override;
  SkillStepResult step(const ActionVector& action) override;

  /// The optimal action for a state in either order (the context is in row 1 in both).
  ActionVector optimal_action(const StateVector& state) const;
  /// The reward rule.
  float reward(const StateVector& state, const ActionVector& action) const;
  const ToyBanditOptions& options() const { return options_; }

 private:
  ToyBanditOptions options_;
  Rng rng_;
  SkillObservation current_;
  bool active_ = false;
};

}  // namespace stap::nn
