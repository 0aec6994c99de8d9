#pragma once

/// @file
/// Labelled executions for the dataset pipeline (stap_reference.md §10.1, issue "The dataset pipeline"):
/// one shard of one primitive at a time, deterministic for (config, shard index).
///
/// Execution j of shard k:
///   1. its seed is a hash of (config.seed, k, j); a stream of it draws a call from the primitive's call
///      table (symbolic_state.hpp) by the table's weights;
///   2. sim::SceneGenerator samples a scene of the call's symbolic state from that seed (derived seeds stand
///      in when it runs out of attempts; a call whose scene cannot be made at all is skipped and counted);
///   3. the action is the reference's training sampler: with p 0.9 the heuristic plus N(0, 0.05) in
///      normalised units (for Place the heuristic position and angle are drawn uniformly over the target's
///      top, the height computed), with p 0.1 uniform in [−1, 1]⁴;
///   4. the simulator executes it; the label is its success (non-argument objects moved or touched fail).
/// Balancing: once `max_failure_fraction` × shard_size failures are kept, further failures are dropped, so a
/// shard holds at least (1 − that) successes. A shard ends with shard_size kept samples, or fails after
/// `max_executions_per_sample` × shard_size executions (the primitive almost never succeeds).
///
/// ODE's generator is process-global (simulator.hpp): one generator per process; parallel generation runs
/// shards in separate processes (stap_data generate --workers).

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "stap_core/config.hpp"
#include "stap_data/dataset_action.hpp"
#include "stap_data/dataset_scenes.hpp"
#include "stap_data/symbolic_state.hpp"
#include "stap_nn/dataset_shard.hpp"
#include "stap_nn/skill_library.hpp"
#include "stap_sim/scene_generator.hpp"

namespace stap::data {

struct DatasetGeneratorConfig {
  std::string primitive = "pick";
  /// Kept samples per shard (reference: 50 000).
  int shard_size = 50000;
  /// Share of a shard that may be failures; later failures are dropped (reference: 30k of 50k).
  double max_failure_fraction = 0.6;
  /// Give up a shard after this many executions per kept sample.
  int max_executions_per_sample = 50;
  /// The dataset's seed; shard k of execution j hashes (seed, k, j).
  std::uint64_t seed = 0;
  double heuristic_probability = 0.9;
  double heuristic_noise = 0.05;
  /// Derived seeds tried when a scene cannot be generated.
  int scene_retries = 3;
  /// "head" or "paper_era" (as SkillEnvironmentConfig).
  std::string simulator_preset = "head";
  sim::SceneGeneratorOptions scene;
  /// Draw only calls of states with at least this many boxes on the rack (0: the reference's whole table).
  /// Shards of crowded racks supplement a dataset where such states are rare (of Place's draw, 7 % has 3 or
  /// more boxes on the rack).
  int min_boxes_on_rack = 0;
  /// Empty: actions from the dataset sampler (dataset_action.hpp). Otherwise a skill library directory whose
  /// actor proposes every action, as the planner does: its deterministic action + N(0, action_policy_noise²),
  /// clamped to [−1, 1], so that the labels land where policy CEM searches (σ 0.3 around the policy). The
  /// manifest records the actor's weights checksum beside the directory.
  std::string action_library;
  double action_policy_noise = 0.3;

  /// @throws stap::ConfigError naming the bad field.
  void validate() const;

  template <class Archive>
  void serialize(Archive& a) {
    using stap::config::Choices;
    using stap::config::Range;
    a.field("primitive", primitive, "the primitive of the dataset", Choices{"pick", "place", "pull", "push"});
    a.field("shard_size", shard_size, "kept samples per shard", Range{1, 10000000});
    a.field("max_failure_fraction", max_failure_fraction, "share of a shard that may be failures", Range{0.0, 1.0});
    a.field("max_executions_per_sample", max_executions_per_sample, "executions per kept sample before giving up",
            Range{1, 100000});
    a.field("seed", seed, "dataset seed");
    a.field("heuristic_probability", heuristic_probability, "probability of the heuristic action", Range{0.0, 1.0});
    a.field("heuristic_noise", heuristic_noise, "noise on the heuristic action (normalised units)", Range{0.0, 2.0});
    a.field("scene_retries", scene_retries, "derived seeds tried when a scene cannot be generated", Range{0, 1000});
    a.field("simulator_preset", simulator_preset, "simulator and normalisation preset", Choices{"head", "paper_era"});
    a.field("scene", scene, "scene generator options");
    a.field("min_boxes_on_rack", min_boxes_on_rack, "draw only calls of states with this many boxes on the rack",
            Range{0, 4});
    a.field("action_library", action_library, "skill library whose actor proposes the actions (empty: the sampler)");
    a.field("action_policy_noise", action_policy_noise, "sigma around the actor's action (normalised units)",
            Range{0.0, 2.0});
  }
};

/// The action sampler's options of a dataset: the config's heuristic probability and noise, the workspace of
/// its simulator preset.
DatasetActionOptions action_options(const DatasetGeneratorConfig& config);

/// The generator block of a shard's manifest: the config (its serialisation) and the action sampler's version
/// (dataset_action_sampler_version). Two shards belong to one dataset only if their blocks are equal.
nlohmann::ordered_json generator_manifest(const DatasetGeneratorConfig& config);

/// Counts of one shard's generation so far.
struct ShardProgress {
  long executions = 0;
  long kept = 0;
  long successes = 0;         ///< kept successes (every success is kept)
  long dropped_failures = 0;  ///< failures dropped by the balance rule
  long scene_failures = 0;    ///< executions skipped because no scene could be generated
  double seconds = 0.0;
  double scene_seconds = 0.0;    ///< of which sampling and settling scenes
  double execute_seconds = 0.0;  ///< of which executing the primitives
};

/// What one call type did over a shard (every execution, the dropped failures included).
struct CallStatistics {
  long executions = 0;
  long successes = 0;
  long scene_failures = 0;
  std::map<std::string, long> failures;  ///< by failure reason name
};

struct GeneratedShard {
  nn::DatasetShardInfo info;
  std::vector<nn::DatasetSample> samples;
  ShardProgress progress;
  /// Keyed by the call's index in the call table.
  std::map<std::uint32_t, CallStatistics> calls;
};

/// Thrown when a shard reaches max_executions_per_sample × shard_size executions before it is full.
class ShardBudgetError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ShardGenerator {
 public:
  /// @throws stap::ConfigError for a bad config.
  explicit ShardGenerator(DatasetGeneratorConfig config);
  ~ShardGenerator();

  const DatasetGeneratorConfig& config() const { return config_; }
  const CallTable& call_table() const { return scenes_->call_table(); }

  /// Generates shard `index`. `progress` (optional) is called every `progress_every` executions and at the
  /// end. @throws ShardBudgetError (see the class).
  GeneratedShard generate(std::uint32_t index, const std::function<void(const ShardProgress&)>& progress = {},
                          long progress_every = 200);

  /// The shard's info (tables, environment, generator config) without generating it.
  nn::DatasetShardInfo shard_info(std::uint32_t index) const;

 private:
  DatasetGeneratorConfig config_;
  sim::Skill skill_ = sim::Skill::kPick;
  std::unique_ptr<DatasetScenes> scenes_;
  std::unique_ptr<nn::SkillLibrary> action_library_;  // set when config_.action_library names one
};

/// The names of the failure reasons in enum order, "none" first (a shard's failure_reasons).
std::vector<std::string> failure_reason_names();

/// The per-call summary of a generated shard as JSON (call text, state text, executions, success rate,
/// failures by reason), for the summary file beside the shard.
nlohmann::ordered_json call_statistics_json(const GeneratedShard& shard);

}  // namespace stap::data
