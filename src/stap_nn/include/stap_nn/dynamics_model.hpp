#pragma once

/// @file
/// The learned dynamics of one skill (reference §5.2): a residual MLP (96 + 4) → 256 → 256 → 96 on the
/// normalised, non-shuffled dynamics state, s' = clamp(s + f([s, a]), −0.5, 0.5), with the static shape
/// features (6–11) copied through and the empty rows left zero — exactly what BatchedRollout computes.
/// The network sees the action as it is in [−1, 1] (the reference rescales it by 1/2 first, which the first
/// layer absorbs).
///
/// Its data: the successful transitions of the skill's saved SAC replay buffer (the reference's
/// skip_failed); each skill's model is trained on its own buffer only, so the reference's stratified batch
/// (512 split equally over the four skills) is a batch of 128 per model.

#include <cstdint>
#include <string>
#include <vector>

#include "stap_core/environment.hpp"
#include "stap_nn/json_values.hpp"
#include "stap_nn/mlp.hpp"
#include "stap_nn/model_file.hpp"
#include "stap_nn/replay_buffer.hpp"

namespace stap::nn {

inline constexpr const char* kDynamicsKind = "dynamics";
inline constexpr const char* kDynamicsNetwork = "dynamics";

/// Transitions as network inputs: [s, a] and s' (dynamics order), plus each one's real-row count.
struct DynamicsDataset {
  MatrixF inputs;   ///< N × 100
  MatrixF targets;  ///< N × 96, the next state
  std::vector<std::uint8_t> num_object_rows;
  Eigen::Index size() const { return inputs.rows(); }
};

/// The successful transitions (reward > 0.5) of `buffer`, in buffer order.
DynamicsDataset successful_transitions(const ReplayBuffer& buffer);

/// Splits `all` by a seeded permutation: the first ⌈fraction·N⌉ of it are held out.
/// @throws stap::InvalidArgumentError unless 0 ≤ fraction < 1.
void split_dataset(const DynamicsDataset& all, double holdout_fraction, std::uint64_t seed, DynamicsDataset& train,
                   DynamicsDataset& holdout);

/// s' as the rollout predicts it for each row of `data.inputs` (clamped, static features and empty rows
/// copied from s), N × 96.
MatrixF predict_next_states(const MlpF& model, const DynamicsDataset& data, ThreadPool* pool = nullptr);

/// Held-out accuracy, as the manifest records it.
struct DynamicsMetrics {
  Eigen::Index transitions = 0;
  double mse = 0;                            ///< mean over real rows' features, normalised units
  std::vector<double> feature_mae;           ///< per feature (12), real rows only, physical units (m, rad)
  double position_error_median_m = 0;        ///< ‖Δxyz‖ over every real object row (end effector included)
  double position_error_p90_m = 0;
  double moved_position_error_median_m = 0;  ///< the same over rows that moved by more than 1 cm
  Json to_json() const;
};

/// @throws stap::InvalidArgumentError for an empty dataset.
DynamicsMetrics evaluate_dynamics(const MlpF& model, const DynamicsDataset& data, const NormalizationTable& table,
                                  ThreadPool* pool = nullptr);

/// What a dynamics model file must match: kind "dynamics", the skill, layout, normalisation, preset and
/// the (96 + 4) → hidden → 96 ReLU architecture.
ModelExpectations dynamics_model_expectations(const SkillEnvironmentInfo& environment,
                                              const std::vector<int>& hidden_sizes = {256, 256});
MlpArchitecture dynamics_architecture(const std::vector<int>& hidden_sizes);

}  // namespace stap::nn
