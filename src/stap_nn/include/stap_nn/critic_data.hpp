#pragma once

/// @file
/// Critic inputs drawn from a skill's saved replay buffer, for fitting the uncertainty models (SCOD's
/// sketch, the ensemble's members): [Γ(s), a] with the other objects shuffled as the SAC batches are, and
/// the reward. Deterministic for a seed.

#include <cstdint>

#include "stap_nn/replay_buffer.hpp"

namespace stap::nn {

struct CriticDataset {
  MatrixF inputs;   ///< N × (96 + 4)
  MatrixF rewards;  ///< N × 1
};

/// `count` transitions drawn uniformly with replacement (seeded).
/// @throws stap::FailedPreconditionError for an empty buffer; stap::InvalidArgumentError for count < 1.
CriticDataset critic_dataset(const ReplayBuffer& buffer, Eigen::Index count, std::uint64_t seed);

}  // namespace stap::nn
