#pragma once

/// @file
/// One primitive's dataset shards in memory, in the compact form the dataset trainers use (issue 13 §3):
/// dynamics-order states, actions, rewards and row counts, concatenated over the shards in index order, plus
/// the train/validation split by a hash of the scene seed (so every execution of one scene falls on one side,
/// and the split does not depend on shard boundaries or sample order), and policy-state batches with the other
/// objects shuffled on every encode (stap::policy_row_order), as the SAC pipeline's replay buffer does.

#include <cstdint>
#include <string>
#include <vector>

#include "stap_core/environment.hpp"
#include "stap_nn/dataset_shard.hpp"
#include "stap_nn/mlp.hpp"
#include "stap_nn/random.hpp"
#include "stap_nn/replay_buffer.hpp"

namespace stap::nn {

struct SkillDataset {
  SkillEnvironmentInfo environment;
  MatrixF states;       ///< N × 96, dynamics order
  MatrixF next_states;  ///< N × 96, dynamics order (empty unless loaded with next states)
  MatrixF actions;      ///< N × 4
  VectorF rewards;      ///< N
  std::vector<std::uint8_t> num_object_rows, num_argument_rows;
  std::vector<std::uint64_t> scene_seeds;
  std::vector<std::string> shards;  ///< the stems read, in order
  Eigen::Index size() const { return rewards.size(); }
  Eigen::Index successes() const;
};

/// Every shard of `primitive` in `data_dir` (list_dataset_shards order). All shards must describe the same
/// environment (skill, layout, normalisation, preset); `max_samples` > 0 keeps only the first that many.
/// @throws FileFormatError naming the directory or shard (none found, damaged, other environment).
SkillDataset load_skill_dataset(const std::string& data_dir, const std::string& primitive, bool with_next_states,
                                Eigen::Index max_samples = 0);
/// The same from shards in memory (tests, tools). @throws FileFormatError for differing environments.
SkillDataset skill_dataset_from_shards(const std::vector<DatasetShard>& shards, bool with_next_states);

/// The salt of the split every dataset trainer uses (critic, actor, dynamics see the same validation scenes).
inline constexpr std::uint64_t kSplitSalt = 13;

/// Whether a scene seed belongs to the validation split: a SplitMix hash of (seed, salt) below
/// `validation_fraction` of the 64-bit range.
bool is_validation_scene(std::uint64_t scene_seed, double validation_fraction, std::uint64_t salt);

struct DatasetSplit {
  std::vector<Eigen::Index> train;
  std::vector<Eigen::Index> validation;
};
/// Indices of each side in ascending order. @throws stap::InvalidArgumentError for a fraction outside [0, 1).
DatasetSplit split_by_scene(const SkillDataset& data, double validation_fraction, std::uint64_t salt);

/// Critic inputs [Γ(s), a] (rows × 100) and rewards (rows × 1) of the samples `indices[begin, begin + rows)`,
/// the other objects shuffled by `rng` (nullptr: ascending order). Reuses the outputs' memory.
void encode_critic_batch(const SkillDataset& data, const std::vector<Eigen::Index>& indices, std::size_t begin,
                         std::size_t rows, Rng* rng, MatrixF& inputs, MatrixF& rewards);
/// Policy states Γ(s) (rows × 96) of those samples, shuffled likewise.
void encode_policy_batch(const SkillDataset& data, const std::vector<Eigen::Index>& indices, std::size_t begin,
                         std::size_t rows, Rng* rng, MatrixF& states);

/// The successful transitions as a replay buffer (dynamics training reads them as it reads SAC's).
/// @throws stap::InvalidArgumentError if the dataset was loaded without next states or has no success.
ReplayBuffer successful_transitions(const SkillDataset& data);

/// A deterministic permutation of 0..n−1 (Fisher–Yates with uniform_index, the same with every library).
std::vector<Eigen::Index> permutation(Eigen::Index n, std::uint64_t seed);

}  // namespace stap::nn
