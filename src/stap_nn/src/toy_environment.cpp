#include "stap_nn/toy_environment.hpp"

#include <algorithm>
#include <cmath>

#include "stap_core/errors.hpp"
#include "stap_core/policy_state.hpp"

namespace stap::nn {

ToyBanditEnvironment::ToyBanditEnvironment(ToyBanditOptions options) : options_(options) {
  if (options_.context_dimension < 1 || options_.context_dimension > kObjectFeatures) {
    throw InvalidArgumentError("ToyBandit: context_dimension must be in [1, 12]");
  }
  if (options_.distractor_rows < 0 || options_.distractor_rows > kMaxObjects - 2) {
    throw InvalidArgumentError("ToyBandit: distractor_rows must be in [0, 6]");
  }
  if (options_.active_dimensions < 1 || options_.active_dimensions > kActionDimension) {
    throw InvalidArgumentError("ToyBandit: active_dimensions must be in [1, 4]");
  }
}

SkillEnvironmentInfo ToyBanditEnvironment::info() const {
  SkillEnvironmentInfo i;
  i.skill = "toy_bandit";
  i.simulator_preset = "";
  return i;
}

SkillObservation ToyBanditEnvironment::reset(std::uint64_t seed) {
  rng_.seed(seed);
  SkillObservation o;
  o.num_argument_rows = 1;
  o.num_object_rows = 1 + options_.distractor_rows;
  for (int f = 0; f < options_.context_dimension; ++f) {
    o.dynamics_state[kObjectFeatures + f] = static_cast<float>(uniform(rng_, -0.5, 0.5));
  }
  for (int r = 2; r <= o.num_object_rows; ++r) {
    for (int f = 0; f < kObjectFeatures; ++f) o.dynamics_state[r * kObjectFeatures + f] = static_cast<float>(uniform(rng_, -0.5, 0.5));
  }
  o.policy_state = o.dynamics_state;
  if (options_.shuffle_policy_state) {
    const std::vector<int> order = policy_row_order(o.num_object_rows, {1}, &rng_);
    for (int k = 0; k < kMaxObjects; ++k) {
      o.policy_state.segment<kObjectFeatures>(k * kObjectFeatures) =
          o.dynamics_state.segment<kObjectFeatures>(order[static_cast<std::size_t>(k)] * kObjectFeatures);
    }
  }
  current_ = o;
  active_ = true;
  return o;
}

ActionVector ToyBanditEnvironment::optimal_action(const StateVector& state) const {
  ActionVector a;
  for (int i = 0; i < kActionDimension; ++i) {
    const double c = state[kObjectFeatures + i % options_.context_dimension];
    a[i] = static_cast<float>(options_.amplitude * std::sin(3.14159265358979323846 * c + 0.7 * i));
  }
  return a;
}

float ToyBanditEnvironment::reward(const StateVector& state, const ActionVector& action) const {
  const ActionVector best = optimal_action(state);
  for (int i = 0; i < options_.active_dimensions; ++i) {
    if (!(std::fabs(action[i] - best[i]) < options_.tolerance)) return 0.0f;
  }
  return 1.0f;
}

ActionVector ToyBanditEnvironment::sample_heuristic_action() {
  if (!active_) throw FailedPreconditionError("ToyBandit: sample_heuristic_action without reset");
  ActionVector a;
  if (uniform01(rng_) < options_.uniform_probability) {
    for (int i = 0; i < kActionDimension; ++i) a[i] = static_cast<float>(uniform(rng_, -1, 1));
  } else {
    a = optimal_action(current_.dynamics_state);
    for (int i = 0; i < kActionDimension; ++i) {
      a[i] = static_cast<float>(std::clamp(a[i] + options_.heuristic_noise * standard_normal(rng_), -1.0, 1.0));
    }
  }
  return a;
}

SkillStepResult ToyBanditEnvironment::step(const ActionVector& action) {
  if (!active_) throw FailedPreconditionError("ToyBandit: step without reset");
  for (int i = 0; i < kActionDimension; ++i) {
    if (!std::isfinite(action[i]) || std::fabs(action[i]) > 1.0f) {
      throw InvalidArgumentError("ToyBandit: action component " + std::to_string(i) + " is " +
                                 std::to_string(action[i]) + ", must be finite and in [-1, 1]");
    }
  }
  active_ = false;
  SkillStepResult r;
  r.reward = reward(current_.dynamics_state, action);
  r.next_dynamics_state = current_.dynamics_state;
  if (r.reward == 0.0f) r.failure = "action outside the tolerance of the optimum";
  return r;
}

}  // namespace stap::nn
