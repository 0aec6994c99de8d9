#include "stap_sim/skill_environment.hpp"

#include <chrono>
#include <cmath>

#include "stap_core/errors.hpp"
#include "stap_core/policy_state.hpp"
#include "stap_sim/action_vector.hpp"
#include "stap_sim/task_spec.hpp"

namespace stap::sim {
namespace {

using Clock = std::chrono::steady_clock;

// Independent streams of one episode, derived from its seed (SplitMix64 finaliser: nearby seeds give
// unrelated streams). The scene itself uses the seed as given, so `stap_sim sample --seed S` shows it.
constexpr std::uint64_t kShuffleStream = 0x5348554646ull;  // "SHUFF"
constexpr std::uint64_t kSamplerStream = 0x53414d50ull;    // "SAMP"
constexpr std::uint64_t kRetryStream = 0x5245545259ull;    // "RETRY"

std::uint64_t mix(std::uint64_t seed, std::uint64_t stream, std::uint64_t index = 0) {
  std::uint64_t z = seed ^ (stream * 0x9e3779b97f4a7c15ull) ^ (index * 0xbf58476d1ce4e5b9ull);
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace

SimulatedSkillEnvironment::SimulatedSkillEnvironment(SkillEnvironmentConfig config) : config_(std::move(config)) {
  const auto skill = parse_skill(config_.skill);
  if (!skill) throw ConfigError("skill", "unknown skill '" + config_.skill + "'");
  skill_ = *skill;
  if (config_.simulator_preset == "head") {
    simulation_ = SimulationConfig{};
    normalization_ = NormalizationTable::head();
  } else if (config_.simulator_preset == "paper_era") {
    simulation_ = SimulationConfig::paper_era();
    normalization_ = NormalizationTable::paper_era();
  } else {
    throw ConfigError("simulator_preset", "must be 'head' or 'paper_era', not '" + config_.simulator_preset + "'");
  }
  // The scene builder's box sizes follow the simulator preset, as the reference's configs pair them.
  config_.scene.box_sizes = simulation_.box_sizes;
  if (config_.task.empty()) config_.task = "train_" + config_.skill;

  TaskSpec task = load_task(config_.task, config_.tasks_dir);
  for (const TaskVariant& v : task.variants) {
    if (v.skeleton.size() != 1 || v.skeleton[0].skill != skill_) {
      throw ConfigError("task", "task '" + task.name + "' (" + task.source + ") must have a one-step skeleton of " +
                                    config_.skill + " in every variant, variant at line " +
                                    std::to_string(v.line) + " has another");
    }
  }
  generator_ = std::make_unique<SceneGenerator>(std::move(task), config_.scene, simulation_);
}

SimulatedSkillEnvironment::~SimulatedSkillEnvironment() = default;

SkillEnvironmentInfo SimulatedSkillEnvironment::info() const {
  SkillEnvironmentInfo i;
  i.skill = config_.skill;
  i.state_layout = kStateLayoutId;
  i.normalization = normalization_;
  i.simulator_preset = config_.simulator_preset;
  return i;
}

const GeneratedScene& SimulatedSkillEnvironment::scene() const {
  if (!has_scene_) throw FailedPreconditionError("SimulatedSkillEnvironment::scene before reset()");
  return scene_;
}

SkillObservation SimulatedSkillEnvironment::reset(std::uint64_t seed) {
  const auto start = Clock::now();
  active_ = false;
  // A scene is a function of its seed: the same seed again (several actions tried on one episode) reuses it.
  const bool same_scene = has_scene_ && seed == episode_seed_;
  has_scene_ = has_scene_ && same_scene;
  // Rejection sampling can run out of attempts for an unlucky seed; a derived seed stands in for it so
  // that every episode index still has a (deterministic) episode.
  for (int retry = 0; !same_scene; ++retry) {
    const std::uint64_t scene_seed = retry == 0 ? seed : mix(seed, kRetryStream, static_cast<std::uint64_t>(retry));
    try {
      scene_ = generator_->generate(scene_seed);
      break;
    } catch (const SceneGenerationError&) {
      if (retry >= config_.scene_retries) throw;
    }
  }
  has_scene_ = true;
  episode_seed_ = seed;
  arguments_ = scene_.skeleton.at(0).args;

  const WorldSnapshot& state = scene_.snapshot;
  argument_rows_.clear();
  for (const std::string& name : arguments_) argument_rows_.push_back(find_object_row(state.objects, name));
  const Observation observation = state.observation();
  SkillObservation obs;
  std::mt19937_64 shuffle(mix(seed, kShuffleStream));
  obs.policy_state = encode_policy_state(observation, argument_rows_,
                                         config_.shuffle_other_objects ? &shuffle : nullptr, normalization_);
  obs.dynamics_state = encode_dynamics_state(observation, argument_rows_, normalization_);
  obs.num_object_rows = static_cast<int>(state.objects.size());
  obs.num_argument_rows = static_cast<int>(argument_rows_.size());
  sampler_rng_.seed(mix(seed, kSamplerStream));
  active_ = true;
  timing_.resets += 1;
  timing_.reset_seconds += seconds_since(start);
  return obs;
}

ActionVector SimulatedSkillEnvironment::sample_heuristic_action() {
  if (!active_) throw FailedPreconditionError("sample_heuristic_action without a current episode: reset() first");
  HeuristicSamplerOptions options;
  options.heuristic_probability = config_.heuristic_probability;
  options.noise_stddev = config_.heuristic_noise;
  return to_action_vector(sample_action(skill_, scene_.snapshot, arguments_, sampler_rng_, options));
}

SkillStepResult SimulatedSkillEnvironment::step(const ActionVector& action) {
  if (!active_) throw FailedPreconditionError("step without a current episode: reset() first");
  const Action a = checked_action(action);
  const auto start = Clock::now();
  active_ = false;
  Simulator& sim = generator_->simulator();
  sim.restore(scene_.snapshot);
  sim.set_seed(episode_seed_);
  last_result_ = sim.execute(PrimitiveCall{config_.skill, arguments_, a});
  SkillStepResult result;
  result.reward = last_result_.success() ? 1.0f : 0.0f;
  result.next_dynamics_state = encode_dynamics_state(last_result_.state.observation(), argument_rows_, normalization_);
  result.failure = failure_text(last_result_);
  timing_.steps += 1;
  timing_.step_seconds += seconds_since(start);
  return result;
}

}  // namespace stap::sim
