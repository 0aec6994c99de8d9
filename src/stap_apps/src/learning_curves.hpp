#pragma once

// Learning curves of a SAC skill run as a PNG: success rates and mean Q over training steps (top panel:
// the stochastic policy's collection success, the deterministic policy's evaluation success, its mean Q),
// and the critic loss (bottom panel).

#include <string>
#include <vector>

#include "stap_nn/sac.hpp"

namespace stap::apps {

/// Writes the plot to `path` (atomically: a temporary, then rename). A run without rows gives empty axes.
/// @throws stap::nn::FileFormatError if the file cannot be written.
void write_learning_curves(const std::string& path, const std::string& title,
                           const std::vector<nn::TrainingRecord>& training,
                           const std::vector<nn::EvaluationRecord>& evaluations);

}  // namespace stap::apps
