#pragma once

/// @file
/// The episodes of a primitive's dataset distribution (stap_reference.md §10.1), shared by the shard
/// generator (generator.hpp) and the held-out environment (dataset_environment.hpp), so that both draw the
/// same calls and scenes for the same seed:
///   - draw_call(seed): a call of the primitive's call table, by the table's weights, from a stream of the seed;
///   - scene(call, seed): sim::SceneGenerator's scene of the call's symbolic state for the seed, or for derived
///     seeds when that fails (at most `scene_retries` of them).
/// One SceneGenerator (and simulator) per symbolic state, made on first use: a state's calls share its scenes'
/// predicates. Not thread-safe (ODE's generator is process-global, simulator.hpp).

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "stap_core/normalization.hpp"
#include "stap_data/symbolic_state.hpp"
#include "stap_sim/scene_generator.hpp"
#include "stap_sim/simulation_config.hpp"

namespace stap::data {

/// A uniform double in [0, 1) from the top 53 bits: unlike std::uniform_real_distribution, the same in every
/// standard library.
double unit_interval(std::uint64_t bits);

/// sim::SimulationConfig and NormalizationTable of a preset name ("head" or "paper_era").
sim::SimulationConfig simulation_for_preset(const std::string& preset);
NormalizationTable normalization_for_preset(const std::string& preset);

/// A scene of one drawn call.
struct DatasetScene {
  std::uint64_t scene_seed = 0;  ///< the seed that gave the scene (the episode's, or a derived one)
  sim::GeneratedScene scene;
};

class DatasetScenes {
 public:
  /// @param scene the generator options; their box sizes are replaced by the preset's.
  /// @param min_boxes_on_rack draws only calls of states with this many boxes on the rack or more
  ///        (keep_crowded_rack_calls); 0 draws from the whole table.
  /// @throws stap::ConfigError for an unknown preset; stap::InvalidArgumentError when no call is left.
  DatasetScenes(sim::Skill skill, sim::SceneGeneratorOptions scene, const std::string& simulator_preset,
                int scene_retries, int min_boxes_on_rack = 0);
  ~DatasetScenes();

  const CallTable& call_table() const { return table_; }

  /// The call of the execution with `seed`, by the table's weights.
  std::uint32_t draw_call(std::uint64_t seed) const;
  /// A scene of `call` for `seed`; nullopt when neither it nor its derived seeds give one.
  std::optional<DatasetScene> scene(std::uint32_t call, std::uint64_t seed);
  /// The simulator of the call's symbolic state (the one its scenes were settled in).
  sim::Simulator& simulator(std::uint32_t call);

 private:
  sim::SceneGenerator& generator_for(std::uint32_t call);

  sim::SceneGeneratorOptions scene_options_;
  std::string simulator_preset_;
  int scene_retries_ = 0;
  CallTable table_;
  std::vector<double> cumulative_;
  std::map<std::uint32_t, std::unique_ptr<sim::SceneGenerator>> generators_;  // by symbolic state index
};

}  // namespace stap::data
