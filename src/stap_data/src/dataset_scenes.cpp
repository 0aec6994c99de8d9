#include "stap_data/dataset_scenes.hpp"

#include <algorithm>

#include "stap_core/errors.hpp"
#include "stap_nn/random.hpp"

namespace stap::data {
namespace {

// Streams of one execution's seed. Part of the shards' definition: changing one changes every dataset.
constexpr std::uint64_t kCallStream = 0x43414c4cull;   // "CALL"
constexpr std::uint64_t kRetryStream = 0x52455452ull;  // "RETR"

}  // namespace

double unit_interval(std::uint64_t bits) { return static_cast<double>(bits >> 11) * 0x1.0p-53; }

sim::SimulationConfig simulation_for_preset(const std::string& preset) {
  if (preset == "head") return sim::SimulationConfig{};
  if (preset == "paper_era") return sim::SimulationConfig::paper_era();
  throw ConfigError("simulator_preset", "must be 'head' or 'paper_era', not '" + preset + "'");
}

NormalizationTable normalization_for_preset(const std::string& preset) {
  if (preset == "head") return NormalizationTable::head();
  if (preset == "paper_era") return NormalizationTable::paper_era();
  throw ConfigError("simulator_preset", "must be 'head' or 'paper_era', not '" + preset + "'");
}

DatasetScenes::DatasetScenes(sim::Skill skill, sim::SceneGeneratorOptions scene, const std::string& simulator_preset,
                             int scene_retries, int min_boxes_on_rack)
    : scene_options_(std::move(scene)), simulator_preset_(simulator_preset), scene_retries_(scene_retries) {
  scene_options_.box_sizes = simulation_for_preset(simulator_preset_).box_sizes;
  table_ = make_call_table(skill);
  keep_crowded_rack_calls(table_, min_boxes_on_rack);
  double total = 0.0;
  for (double w : table_.weights) cumulative_.push_back(total += w);
}

DatasetScenes::~DatasetScenes() = default;

std::uint32_t DatasetScenes::draw_call(std::uint64_t seed) const {
  const double u = unit_interval(nn::derive_seed(seed, kCallStream, 0));
  const auto drawn = std::upper_bound(cumulative_.begin(), cumulative_.end(), u * cumulative_.back()) -
                     cumulative_.begin();
  return static_cast<std::uint32_t>(std::min<std::size_t>(static_cast<std::size_t>(drawn), table_.calls.size() - 1));
}

sim::SceneGenerator& DatasetScenes::generator_for(std::uint32_t call) {
  const std::uint32_t state = table_.calls.at(call).state;
  auto it = generators_.find(state);
  if (it == generators_.end()) {
    it = generators_
             .emplace(state, std::make_unique<sim::SceneGenerator>(make_task(table_, call), scene_options_,
                                                                  simulation_for_preset(simulator_preset_)))
             .first;
  }
  return *it->second;
}

std::optional<DatasetScene> DatasetScenes::scene(std::uint32_t call, std::uint64_t seed) {
  sim::SceneGenerator& generator = generator_for(call);
  for (int retry = 0; retry <= scene_retries_; ++retry) {
    const std::uint64_t scene_seed =
        retry == 0 ? seed : nn::derive_seed(seed, kRetryStream, static_cast<std::uint64_t>(retry));
    try {
      return DatasetScene{scene_seed, generator.generate(scene_seed)};
    } catch (const sim::SceneGenerationError&) {
    }
  }
  return std::nullopt;
}

sim::Simulator& DatasetScenes::simulator(std::uint32_t call) { return generator_for(call).simulator(); }

}  // namespace stap::data
