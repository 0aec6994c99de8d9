#pragma once

/// @file
/// Training one skill's dynamics model (reference §5.2) from its saved SAC replay buffer: the successful
/// transitions, 10 % held out, MSE on the residual s' − s with Adam (lr 5e-4, batch 128 = the reference's
/// 512 split over four skills). Resumable (RegressionTrainer's checkpoints); the model file's manifest
/// records the held-out metrics (per-feature error, position error median and p90).

#include <functional>
#include <string>
#include <vector>

#include "stap_nn/dynamics_model.hpp"
#include "stap_nn/regression_trainer.hpp"

namespace stap::nn {

struct DynamicsConfig {
  std::vector<int> hidden_sizes{256, 256};
  double holdout_fraction = 0.1;
  double init_gain = 1.0;
  RegressionConfig training;

  template <class Archive>
  void serialize(Archive& a) {
    using config::Range;
    a.field("hidden_sizes", hidden_sizes, "hidden layer widths", Range(1, 65536));
    a.field("holdout_fraction", holdout_fraction, "share of the successful transitions held out", Range(0, 0.9));
    a.field("init_gain", init_gain, "orthogonal initialisation gain", Range(1e-3, 10));
    a.field("training", training, "optimisation and schedule");
  }
};

/// The skill, layout, normalisation and preset that a replay buffer's saved description names.
/// @throws FileFormatError for a missing or malformed field.
SkillEnvironmentInfo environment_from_description(const Json& description);

struct DynamicsTrainingOptions {
  std::string output_directory;  ///< gets dynamics.{safetensors,json}, the checkpoint and the CSV logs
  std::function<void(const RegressionProgress&)> on_progress;
};

/// Trains (resuming a checkpoint in the output directory if there is one) and writes the model file
/// `<output_directory>/dynamics`. Returns the held-out metrics.
/// @throws stap::InvalidArgumentError if the buffer holds no successful transition; as RegressionTrainer.
DynamicsMetrics train_dynamics(const DynamicsConfig& config, const ReplayBuffer& buffer,
                               const SkillEnvironmentInfo& environment, const DynamicsTrainingOptions& options);

}  // namespace stap::nn
