#include "stap_data/generator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <random>

#include "stap_core/errors.hpp"
#include "stap_core/policy_state.hpp"
#include "stap_data/dataset_action.hpp"
#include "stap_nn/json_config.hpp"
#include "stap_nn/random.hpp"
#include "stap_sim/simulation_config.hpp"

namespace stap::data {
namespace {

using Clock = std::chrono::steady_clock;

// Streams of one execution, derived from its seed (with those of dataset_scenes.cpp).
constexpr std::uint64_t kExecutionStream = 0x45584543ull;  // "EXEC"
constexpr std::uint64_t kActionStream = 0x41435431ull;     // "ACT1"
constexpr std::uint64_t kShuffleStream = 0x53485546ull;    // "SHUF": the other objects' order in the actor's state

// The checksum of the proposing actor's weights, from its manifest. @throws nn::FileFormatError.
std::string actor_weights_checksum(const DatasetGeneratorConfig& config) {
  return nn::read_manifest((std::filesystem::path(config.action_library) / config.primitive / "sac").string())
      .weights_fnv1a64;
}

}  // namespace

void DatasetGeneratorConfig::validate() const {
  if (!sim::parse_skill(primitive)) throw ConfigError("primitive", "unknown primitive '" + primitive + "'");
  if (shard_size < 1) throw ConfigError("shard_size", "must be at least 1");
  if (!(max_failure_fraction >= 0.0 && max_failure_fraction <= 1.0)) {
    throw ConfigError("max_failure_fraction", "must be in [0, 1]");
  }
  if (max_executions_per_sample < 1) throw ConfigError("max_executions_per_sample", "must be at least 1");
  if (min_boxes_on_rack < 0 || min_boxes_on_rack > 4) throw ConfigError("min_boxes_on_rack", "must be in [0, 4]");
  if (!(action_policy_noise >= 0.0 && action_policy_noise <= 2.0)) {
    throw ConfigError("action_policy_noise", "must be in [0, 2]");
  }
  if (simulator_preset != "head" && simulator_preset != "paper_era") {
    throw ConfigError("simulator_preset", "must be 'head' or 'paper_era', not '" + simulator_preset + "'");
  }
  scene.validate();
}

std::vector<std::string> failure_reason_names() {
  std::vector<std::string> out;
  for (int r = 0; r <= static_cast<int>(sim::FailureReason::kPhysicsError); ++r) {
    out.emplace_back(sim::to_string(static_cast<sim::FailureReason>(r)));
  }
  return out;
}

ShardGenerator::ShardGenerator(DatasetGeneratorConfig config) : config_(std::move(config)) {
  config_.validate();
  skill_ = *sim::parse_skill(config_.primitive);
  // The manifests record the box sizes the scenes use: the preset's.
  config_.scene.box_sizes = simulation_for_preset(config_.simulator_preset).box_sizes;
  scenes_ = std::make_unique<DatasetScenes>(skill_, config_.scene, config_.simulator_preset, config_.scene_retries,
                                            config_.min_boxes_on_rack);
  if (!config_.action_library.empty()) {
    nn::SkillLibraryOptions options;
    options.skills = {config_.primitive};
    options.normalization = normalization_for_preset(config_.simulator_preset);
    options.simulator_preset = config_.simulator_preset;
    action_library_ = nn::SkillLibrary::load(config_.action_library, options);
  }
}

ShardGenerator::~ShardGenerator() = default;

nn::DatasetShardInfo ShardGenerator::shard_info(std::uint32_t index) const {
  nn::DatasetShardInfo info;
  info.primitive = config_.primitive;
  info.shard_index = index;
  info.seed = config_.seed;
  info.environment.skill = config_.primitive;
  info.environment.state_layout = kStateLayoutId;
  info.environment.normalization = normalization_for_preset(config_.simulator_preset);
  info.environment.simulator_preset = config_.simulator_preset;
  const CallTable& table = scenes_->call_table();
  for (const SymbolicState& s : table.states) info.symbolic_states.push_back(s.to_string());
  for (const DatasetCall& c : table.calls) {
    info.calls.push_back(c.action.to_string());
    info.call_symbolic_state.push_back(c.state);
  }
  info.failure_reasons = failure_reason_names();
  info.generator = generator_manifest(config_);
  return info;
}

DatasetActionOptions action_options(const DatasetGeneratorConfig& config) {
  DatasetActionOptions options;
  options.heuristic_probability = config.heuristic_probability;
  options.noise_stddev = config.heuristic_noise;
  const sim::SimulationConfig simulation = simulation_for_preset(config.simulator_preset);
  options.workspace_x_min = simulation.workspace_x_min;
  options.workspace_radius = simulation.workspace_radius;
  return options;
}

nlohmann::ordered_json generator_manifest(const DatasetGeneratorConfig& config) {
  nlohmann::ordered_json j = nn::config_to_json(config);
  // Left out at their defaults, so that the manifests of shards generated before they existed still match.
  if (config.min_boxes_on_rack == 0) j.erase("min_boxes_on_rack");
  if (config.action_library.empty()) {
    j.erase("action_library");
    j.erase("action_policy_noise");
  } else {
    // The labels depend on the actor, and the directory could hold another one later.
    j["action_library_weights"] = actor_weights_checksum(config);
  }
  j["action_sampler"] = dataset_action_sampler_version(*sim::parse_skill(config.primitive));
  return j;
}

GeneratedShard ShardGenerator::generate(std::uint32_t index, const std::function<void(const ShardProgress&)>& progress,
                                        long progress_every) {
  const auto start = Clock::now();
  GeneratedShard shard;
  shard.info = shard_info(index);
  ShardProgress& p = shard.progress;
  const long max_failures = static_cast<long>(std::floor(config_.max_failure_fraction * config_.shard_size));
  const long budget = static_cast<long>(config_.max_executions_per_sample) * config_.shard_size;
  const NormalizationTable normalization = normalization_for_preset(config_.simulator_preset);
  const CallTable& table = scenes_->call_table();
  long failures_kept = 0;
  shard.samples.reserve(static_cast<std::size_t>(config_.shard_size));

  for (std::uint64_t j = 0; p.kept < config_.shard_size; ++j) {
    if (p.executions >= budget) {
      throw ShardBudgetError(config_.primitive + " shard " + std::to_string(index) + ": only " +
                             std::to_string(p.kept) + " of " + std::to_string(config_.shard_size) +
                             " samples kept after " + std::to_string(p.executions) +
                             " executions (max_executions_per_sample " +
                             std::to_string(config_.max_executions_per_sample) + ")");
    }
    ++p.executions;
    const std::uint64_t seed = nn::derive_seed(config_.seed, kExecutionStream + index, j);
    const std::uint32_t call = scenes_->draw_call(seed);
    CallStatistics& stats = shard.calls[call];
    ++stats.executions;
    const auto scene_start = Clock::now();
    std::optional<DatasetScene> drawn = scenes_->scene(call, seed);
    const auto execute_start = Clock::now();
    p.scene_seconds += std::chrono::duration<double>(execute_start - scene_start).count();
    if (!drawn) {
      ++p.scene_failures;
      ++stats.scene_failures;
      continue;
    }
    const sim::SkeletonAction& action = table.calls[call].action;
    const WorldSnapshot& state = drawn->scene.snapshot;
    std::mt19937_64 action_rng(nn::derive_seed(seed, kActionStream, 0));
    std::vector<int> argument_rows;
    for (const std::string& name : action.args) argument_rows.push_back(find_object_row(state.objects, name));
    sim::Action a{};
    if (action_library_) {
      std::mt19937_64 shuffle(nn::derive_seed(seed, kShuffleStream, 0));
      const StateVector policy_state = encode_policy_state(state.observation(), argument_rows, &shuffle, normalization);
      a = planner_like_action(action_library_->skill(config_.primitive), policy_state, config_.action_policy_noise,
                              action_rng);
    } else {
      a = dataset_action(skill_, state, action.args, action_rng, action_options(config_));
    }

    sim::Simulator& simulator = scenes_->simulator(call);
    simulator.restore(state);
    simulator.set_seed(drawn->scene_seed);
    const sim::PrimitiveResult result = simulator.execute(sim::PrimitiveCall{config_.primitive, action.args, a});
    p.execute_seconds += std::chrono::duration<double>(Clock::now() - execute_start).count();
    const bool success = result.success();
    if (success) {
      ++stats.successes;
    } else {
      ++stats.failures[sim::to_string(result.failure)];
      if (failures_kept >= max_failures) {
        ++p.dropped_failures;
        continue;
      }
      ++failures_kept;
    }

    nn::DatasetSample sample;
    sample.transition.state = encode_dynamics_state(state.observation(), argument_rows, normalization);
    sample.transition.next_state = encode_dynamics_state(result.state.observation(), argument_rows, normalization);
    for (int i = 0; i < kActionDimension; ++i) sample.transition.action[i] = static_cast<float>(a[static_cast<std::size_t>(i)]);
    sample.transition.reward = success ? 1.0f : 0.0f;
    sample.transition.num_object_rows = static_cast<int>(state.objects.size());
    sample.transition.num_argument_rows = static_cast<int>(argument_rows.size());
    sample.call = call;
    sample.scene_seed = drawn->scene_seed;
    sample.failure = static_cast<std::uint8_t>(result.failure);
    shard.samples.push_back(std::move(sample));
    ++p.kept;
    if (success) ++p.successes;
    if (progress && progress_every > 0 && p.executions % progress_every == 0) {
      p.seconds = std::chrono::duration<double>(Clock::now() - start).count();
      progress(p);
    }
  }
  p.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  if (progress) progress(p);
  return shard;
}

nlohmann::ordered_json call_statistics_json(const GeneratedShard& shard) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const auto& [call, stats] : shard.calls) {
    nlohmann::ordered_json row;
    row["call"] = shard.info.calls.at(call);
    row["symbolic_state"] = shard.info.symbolic_states.at(shard.info.call_symbolic_state.at(call));
    row["executions"] = stats.executions;
    row["successes"] = stats.successes;
    row["scene_failures"] = stats.scene_failures;
    row["failures"] = stats.failures;
    out.push_back(row);
  }
  return out;
}

}  // namespace stap::data
