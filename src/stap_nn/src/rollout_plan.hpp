#pragma once

// Internal to the rollout: a skeleton step's networks with the step's row orderings folded into their
// weights (see rollout.hpp), and the checks that the networks fit.

#include <array>
#include <vector>

#include "stap_nn/rollout.hpp"

namespace stap::nn::detail {

/// A dense layer as the rollout runs it: y = act(x · Wᵀ + b), W [out, in] row-major (not owned).
struct FoldedLayer {
  const float* weight = nullptr;
  const float* bias = nullptr;
  Eigen::Index in = 0, out = 0;
  bool relu = false;
};

/// One network: its layers (layer 0 of the critics and dynamics is run as part of the step's fused first
/// layer) and where its first-layer outputs sit in that fused output.
struct FoldedNet {
  std::vector<FoldedLayer> layers;
  Eigen::Index first_offset = 0;
};

struct StepPlan {
  const RolloutSkill* skill = nullptr;
  std::array<int, kMaxObjects> policy_rows{};    // policy row k reads scene row policy_rows[k]
  std::array<int, kMaxObjects> dynamics_rows{};  // dynamics row k reads scene row dynamics_rows[k]
  // The fused first layer of the critics and the dynamics, columns in scene order.
  Eigen::Index first_width = 0;
  MatrixF first_state;   // first_width × 96
  MatrixF first_action;  // first_width × 4
  VectorF first_bias;    // first_width
  std::vector<FoldedNet> critics;
  FoldedNet dynamics;    // its last layer is dynamics_last_*: rows in scene order
  MatrixF dynamics_last_weight;
  VectorF dynamics_last_bias;
  FoldedNet actor;       // its first layer is actor_first_weight: columns in scene order
  MatrixF actor_first_weight;
};

/// Validates `problem` and fills one plan per step (reusing the plans' memory). With `with_actors` the
/// skills' actors are folded too, where they have one (check_actors first when they must). `shuffle`
/// (problem.shuffle_rng, or null so that sizing draws nothing) shuffles the policy orders.
/// @throws stap::InvalidArgumentError as BatchedRollout::run.
void plan_rollout(const RolloutProblem& problem, bool with_actors, std::mt19937_64* shuffle,
                  std::vector<StepPlan>& steps);

/// @throws stap::InvalidArgumentError naming the step whose skill has no actor or a misshaped one.
void check_actors(const RolloutProblem& problem);

/// Raises the packing-scratch size and widest/first/actor widths that `step` needs with chunks ≤ rows.
void plan_sizes(const StepPlan& step, Eigen::Index rows, Eigen::Index& scratch, Eigen::Index& widest,
                Eigen::Index& first_width, Eigen::Index& actor_width);

}  // namespace stap::nn::detail
