#pragma once

// Learning curves of a SAC skill run as a PNG: success rates and mean Q over training steps (top panel:
// the stochastic policy's collection success, the deterministic policy's evaluation success, its mean Q),
// and the critic loss (bottom panel).

#include <string>
#include <vector>

#include "stap_nn/dataset_actor.hpp"
#include "stap_nn/dataset_critic.hpp"
#include "stap_nn/sac.hpp"

namespace stap::apps {

/// Writes the plot to `path` (atomically: a temporary, then rename). A run without rows gives empty axes.
/// @throws stap::nn::FileFormatError if the file cannot be written.
void write_learning_curves(const std::string& path, const std::string& title,
                           const std::vector<nn::TrainingRecord>& training,
                           const std::vector<nn::EvaluationRecord>& evaluations);

/// The dataset critic's curves: validation AUROC and ECE of clip(min Q) (top), training and validation loss
/// (bottom), over training steps. @throws stap::nn::FileFormatError if the file cannot be written.
void write_critic_curves(const std::string& path, const std::string& title,
                         const std::vector<nn::CriticEvaluationRecord>& records);

/// The dataset actor's curves: validation and training min Q (top), entropy and its target (bottom).
void write_actor_curves(const std::string& path, const std::string& title,
                        const std::vector<nn::ActorEvaluationRecord>& records, double target_entropy);

}  // namespace stap::apps
