#pragma once

/// @file
/// Batched rollouts through the learned models: the inner loop of every STAP planner (reference §6).
///
/// For an initial state, a skeleton (one skill per step with its argument rows) and a batch of action plans
/// [T, B, 4], the residual dynamics are rolled forward in normalised units,
///   ŝ_{t+1} = clamp(ŝ_t + f_t([Γᵈ_t(ŝ_t), a_t]), −0.5, 0.5)    (reference §5.2)
/// with the static shape features (6–11) copied through and the empty rows left as they are, and the plan is
/// scored by log p = Σ_t log clamp(min_h Q_{t,h}([Γ_t(ŝ_t), a_t]), 1e-6, 1). "policy" mode instead takes
/// a_t = clamp(tanh(μ_t(Γ_t(ŝ_t))), −1, 1), the deterministic policy along the predicted states.
///
/// States are kept in observation (scene) row order the whole time, so no sample is ever copied or
/// reordered: the row orderings Γ_t (policy and critics) and Γᵈ_t (dynamics) are folded into the networks
/// once per call by permuting the columns of their first layers and the rows of the dynamics' last layer.
/// The first layers of all networks of a step (both critics, the dynamics, the actor in policy mode) share
/// their input and run as one GEMM; the state part and the 4-D action part are separate products, so the
/// state buffer needs no concatenation. The batch is split into chunks that run the whole skeleton on one
/// thread of the pool with that thread's cache-resident activations; GEMMs go through Eigen's kernels with
/// caller-owned packing buffers, biases are the GEMM's initial C and ReLU is one pass over the chunk.
/// After reserve() nothing is allocated per sample: a call allocates only the few small row-order vectors
/// of stap::policy_row_order, whatever the batch.

#include <array>
#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "stap_core/environment.hpp"
#include "stap_core/object_state.hpp"
#include "stap_core/policy_state.hpp"
#include "stap_nn/mlp.hpp"
#include "stap_nn/thread_pool.hpp"

namespace stap::nn {

/// Per-sample mean and standard deviation of Q (SCOD, ensembles). Implementations keep one workspace per
/// pool worker, so evaluate() may run concurrently for distinct workers.
class QUncertainty {
 public:
  virtual ~QUncertainty();
  /// Critic input width (96 + 4).
  virtual int input_size() const = 0;
  /// Grows the per-worker workspaces (call before evaluate; evaluate itself must not allocate).
  virtual void reserve(Eigen::Index max_rows, int num_workers) = 0;
  /// Q mean and std of each row of `inputs` (rows × input_size(), policy order + action) into mean[i], std[i].
  /// Precondition: reserve() was called with max_rows ≥ rows and num_workers > worker.
  virtual void evaluate(const ConstRowMatrixRef<float>& inputs, float* mean, float* std, int worker) = 0;
};

/// The learned models of one skill that a rollout uses (not owned).
struct RolloutSkill {
  std::string name;
  std::vector<const MlpF*> critics;      ///< Q-heads, (96 + 4) → … → 1, ReLU hidden, identity output
  const MlpF* dynamics = nullptr;        ///< residual model, (96 + 4) → … → 96, ReLU hidden, identity output
  const MlpF* actor = nullptr;           ///< 96 → … → 8 (μ, log σ); needed only in policy mode
  QUncertainty* uncertainty = nullptr;   ///< optional: fills the per-step Q mean/std
};

/// One step of a skeleton: the skill and its argument rows (observation rows 1..num_object_rows).
struct RolloutStep {
  const RolloutSkill* skill = nullptr;
  std::vector<int> argument_rows;
};

struct RolloutProblem {
  /// Normalised observation in scene row order (row r = observation row r, 12 features each), as
  /// stap::normalize produces it; rows past num_object_rows are never changed.
  StateVector initial_state = StateVector::Zero();
  int num_object_rows = 0;  ///< real rows after the end effector, 0..7
  std::vector<RolloutStep> steps;
  /// Shuffles the non-argument objects of each step's policy order, as the reference's encoder does (one
  /// order per step and call); nullptr keeps them in ascending order.
  std::mt19937_64* shuffle_rng = nullptr;
  /// Copy features 6–11 through the dynamics (the reference's rigid_body); false applies the network to
  /// every feature (the plain rollout of shared/bench/torch_rollout.py).
  bool keep_static_features = true;
};

struct RolloutOptions {
  int top_k = 1;                    ///< best samples whose predicted states are returned
  bool compute_uncertainty = true;  ///< use the skills' QUncertainty where present
};

struct RolloutResult {
  VectorF log_success;                 ///< [B] Σ_t log clamp(min_h Q, 1e-6, 1)
  MatrixF q_mean;                      ///< [T, B] clamp(min_h Q, 0, 1), or the uncertainty model's mean
  MatrixF q_std;                       ///< [T, B] 0 without an uncertainty model
  MatrixF actions;                     ///< [T·B, 4] the actions used (row t·B + b); filled in policy mode
  std::vector<int> best;               ///< the top_k sample indices, best first (ties: lower index)
  MatrixF best_states;                 ///< [top_k·(T + 1), 96] row i·(T+1) + t: ŝ_t of sample best[i]
};

/// The rollout engine: owns the folded weights, the per-worker activations and the state trajectories.
/// Not thread-safe (one run at a time); it uses the pool's threads inside run().
class BatchedRollout {
 public:
  /// @param pool threads to use (not owned, may be null: single-threaded).
  explicit BatchedRollout(ThreadPool* pool = nullptr);
  ~BatchedRollout();
  BatchedRollout(const BatchedRollout&) = delete;
  BatchedRollout& operator=(const BatchedRollout&) = delete;

  /// Rows per chunk (one task of the pool). Default 256. @throws stap::InvalidArgumentError for rows < 1.
  void set_chunk_rows(Eigen::Index rows);

  /// Sizes every buffer for `problem` with batches up to `max_batch`, so that run() on it (or a smaller
  /// batch, the same skills) does not allocate. run() calls it when it needs more.
  void reserve(const RolloutProblem& problem, Eigen::Index max_batch, const RolloutOptions& options);

  /// Rolls `batch` action plans out. `actions` holds [T, B, 4] row-major (row t·B + b), values in [−1, 1]
  /// (not checked here; the servers validate), or is null for the policy rollout. The result's buffers
  /// are reused across calls.
  /// @throws stap::InvalidArgumentError for an empty skeleton, a step without a skill, critics or dynamics,
  ///         networks of the wrong shape, a missing actor in policy mode, bad argument rows, batch < 1 or
  ///         top_k outside [0, batch].
  void run(const RolloutProblem& problem, Eigen::Index batch, const float* actions, const RolloutOptions& options,
           RolloutResult& result);

  /// Floating-point operations of run() per sample-step for `skill` (2 per multiply-add), policy mode
  /// and uncertainty excluded.
  static double flops_per_sample_step(const RolloutSkill& skill);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The step-by-step computation the reference describes, one sample at a time with MlpF::predict and
/// stap::policy_row_order (slow, allocating): the oracle of the tests. Same inputs and outputs as run()
/// (no uncertainty, no top-k states).
/// @throws as BatchedRollout::run.
void reference_rollout(const RolloutProblem& problem, Eigen::Index batch, const float* actions,
                       RolloutResult& result);

}  // namespace stap::nn
