// The rollout as the reference describes it, one sample and one step at a time: encode (reorder) the state
// for the policy/critics and for the dynamics, predict, clamp, copy the static features, decode back.
// Slow and allocating on purpose: it shares no code with BatchedRollout beyond the networks.

#include <algorithm>
#include <cmath>

#include "rollout_plan.hpp"
#include "stap_core/errors.hpp"
#include "stap_nn/rollout.hpp"

namespace stap::nn {

using Eigen::Index;

namespace {

// x[k-th row] = s[order[k]-th row], followed by `tail`.
MatrixF reorder(const StateVector& s, const std::vector<int>& order, const float* tail, int tail_size) {
  MatrixF x(1, kStateDimension + tail_size);
  for (int k = 0; k < kMaxObjects; ++k) {
    x.block(0, k * kObjectFeatures, 1, kObjectFeatures) = s.segment<kObjectFeatures>(order[k] * kObjectFeatures);
  }
  for (int i = 0; i < tail_size; ++i) x(0, kStateDimension + i) = tail[i];
  return x;
}

}  // namespace

void reference_rollout(const RolloutProblem& problem, Index batch, const float* actions, RolloutResult& result) {
  const Index T = static_cast<Index>(problem.steps.size());
  if (T == 0) throw InvalidArgumentError("rollout skeleton is empty");
  if (batch < 1) throw InvalidArgumentError("rollout batch must be ≥ 1");
  if (actions == nullptr) detail::check_actors(problem);
  std::vector<std::vector<int>> policy(T), dynamics(T);
  for (Index t = 0; t < T; ++t) {
    const RolloutStep& step = problem.steps[static_cast<std::size_t>(t)];
    if (step.skill == nullptr || step.skill->dynamics == nullptr || step.skill->critics.empty()) {
      throw InvalidArgumentError("rollout step " + std::to_string(t) + ": incomplete skill");
    }
    policy[t] = policy_row_order(problem.num_object_rows, step.argument_rows, problem.shuffle_rng);
    dynamics[t] = dynamics_row_order(problem.num_object_rows, step.argument_rows);
  }
  result.log_success = VectorF::Zero(batch);
  result.q_mean.resize(T, batch);
  result.q_std = MatrixF::Zero(T, batch);
  result.actions.resize(T * batch, kActionDimension);
  const int real_rows = problem.num_object_rows + 1;
  for (Index b = 0; b < batch; ++b) {
    StateVector s = problem.initial_state;
    for (Index t = 0; t < T; ++t) {
      const RolloutSkill& skill = *problem.steps[static_cast<std::size_t>(t)].skill;
      float a[kActionDimension];
      if (actions) {
        std::copy_n(actions + (t * batch + b) * kActionDimension, kActionDimension, a);
      } else {
        const MatrixF out = skill.actor->predict(reorder(s, policy[t], nullptr, 0));
        for (int i = 0; i < kActionDimension; ++i) a[i] = std::clamp(std::tanh(out(0, i)), -1.0f, 1.0f);
      }
      for (int i = 0; i < kActionDimension; ++i) result.actions(t * batch + b, i) = a[i];

      const MatrixF critic_input = reorder(s, policy[t], a, kActionDimension);
      float q = 0;
      for (std::size_t h = 0; h < skill.critics.size(); ++h) {
        const float qh = skill.critics[h]->predict(critic_input)(0, 0);
        q = h == 0 ? qh : std::min(q, qh);
      }
      result.log_success(b) += std::log(std::clamp(q, 1e-6f, 1.0f));
      result.q_mean(t, b) = std::clamp(q, 0.0f, 1.0f);

      const MatrixF x = reorder(s, dynamics[t], a, kActionDimension);
      const MatrixF f = skill.dynamics->predict(x);
      StateVector next = s;
      // Real rows come first in the dynamics order; decode writes row k back to scene row order[k].
      for (int k = 0; k < real_rows; ++k) {
        const int end = problem.keep_static_features ? feature::kFirstStatic : kObjectFeatures;
        for (int i = 0; i < end; ++i) {
          const int from = k * kObjectFeatures + i;
          next(dynamics[t][k] * kObjectFeatures + i) = std::clamp(x(0, from) + f(0, from), -0.5f, 0.5f);
        }
      }
      s = next;
    }
  }
}

}  // namespace stap::nn
