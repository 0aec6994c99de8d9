#pragma once

/// @file
/// The dataset distribution as a stap::SkillEnvironment, for measuring skills on held-out episodes of the
/// distribution their datasets came from (any seed the shards did not use: they hash (dataset seed, shard, j)).
///
/// An episode: reset(seed) draws a call and its scene exactly as the shard generator does for an execution
/// seed (dataset_scenes.hpp), and encodes Γ (other objects shuffled by a stream of the seed) and the dynamics
/// state; sample_heuristic_action() is the dataset action sampler (dataset_action.hpp); step(action) restores
/// the scene, executes the primitive and ends the episode. Deterministic for the seed; a reset with the seed
/// of the current scene reuses that scene (it would be generated the same). Not thread-safe.

#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "stap_core/environment.hpp"
#include "stap_data/dataset_scenes.hpp"
#include "stap_data/generator.hpp"
#include "stap_sim/primitive.hpp"

namespace stap::data {

class DatasetSkillEnvironment : public SkillEnvironment {
 public:
  /// Uses the config's primitive, scene options, preset, scene retries and sampler settings.
  /// @throws stap::ConfigError for a bad config.
  explicit DatasetSkillEnvironment(DatasetGeneratorConfig config);
  ~DatasetSkillEnvironment() override;

  SkillEnvironmentInfo info() const override;
  /// @throws sim::SceneGenerationError when neither the seed nor its retries give a scene of the drawn call.
  SkillObservation reset(std::uint64_t seed) override;
  ActionVector sample_heuristic_action() override;
  SkillStepResult step(const ActionVector& action) override;

  const CallTable& call_table() const { return scenes_->call_table(); }
  /// The current (or last) episode's call index, scene and arguments.
  /// @throws stap::FailedPreconditionError before the first reset().
  std::uint32_t call() const;
  const sim::GeneratedScene& scene() const;
  const std::vector<std::string>& arguments() const;

 private:
  void require_scene(const char* what) const;

  DatasetGeneratorConfig config_;
  sim::Skill skill_ = sim::Skill::kPick;
  NormalizationTable normalization_;
  std::unique_ptr<DatasetScenes> scenes_;
  bool has_scene_ = false;
  bool active_ = false;
  std::uint32_t call_ = 0;
  std::uint64_t episode_seed_ = 0;
  DatasetScene scene_;
  std::vector<int> argument_rows_;
  std::mt19937_64 sampler_rng_;
};

}  // namespace stap::data
