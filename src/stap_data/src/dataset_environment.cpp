#include "stap_data/dataset_environment.hpp"

#include <cmath>

#include "stap_core/errors.hpp"
#include "stap_core/policy_state.hpp"
#include "stap_data/dataset_action.hpp"
#include "stap_sim/action_vector.hpp"
#include "stap_nn/random.hpp"

namespace stap::data {
namespace {

// Streams of a held-out episode's seed, apart from those of the call and the scene (dataset_scenes.cpp).
constexpr std::uint64_t kShuffleStream = 0x53485546ull;  // "SHUF"
constexpr std::uint64_t kSamplerStream = 0x53414d50ull;  // "SAMP"

}  // namespace

DatasetSkillEnvironment::DatasetSkillEnvironment(DatasetGeneratorConfig config) : config_(std::move(config)) {
  config_.validate();
  skill_ = *sim::parse_skill(config_.primitive);
  normalization_ = normalization_for_preset(config_.simulator_preset);
  scenes_ = std::make_unique<DatasetScenes>(skill_, config_.scene, config_.simulator_preset, config_.scene_retries);
}

DatasetSkillEnvironment::~DatasetSkillEnvironment() = default;

SkillEnvironmentInfo DatasetSkillEnvironment::info() const {
  SkillEnvironmentInfo i;
  i.skill = config_.primitive;
  i.state_layout = kStateLayoutId;
  i.normalization = normalization_;
  i.simulator_preset = config_.simulator_preset;
  return i;
}

void DatasetSkillEnvironment::require_scene(const char* what) const {
  if (!has_scene_) throw FailedPreconditionError(std::string("DatasetSkillEnvironment::") + what + " before reset()");
}

std::uint32_t DatasetSkillEnvironment::call() const {
  require_scene("call");
  return call_;
}

const sim::GeneratedScene& DatasetSkillEnvironment::scene() const {
  require_scene("scene");
  return scene_.scene;
}

const std::vector<std::string>& DatasetSkillEnvironment::arguments() const {
  require_scene("arguments");
  return call_table().calls[call_].action.args;
}

SkillObservation DatasetSkillEnvironment::reset(std::uint64_t seed) {
  active_ = false;
  // A scene is a function of its seed: the same seed again (several actions tried on one episode) reuses it.
  if (!has_scene_ || seed != episode_seed_) {
    has_scene_ = false;
    const std::uint32_t call = scenes_->draw_call(seed);
    std::optional<DatasetScene> drawn = scenes_->scene(call, seed);
    if (!drawn) {
      throw sim::SceneGenerationError("no scene of " + call_table().calls[call].action.to_string() + " for seed " +
                                      std::to_string(seed) + " or its " + std::to_string(config_.scene_retries) +
                                      " retries",
                                      sim::GenerationStats{});
    }
    call_ = call;
    scene_ = std::move(*drawn);
    episode_seed_ = seed;
    has_scene_ = true;
  }
  const WorldSnapshot& state = scene_.scene.snapshot;
  argument_rows_.clear();
  for (const std::string& name : arguments()) argument_rows_.push_back(find_object_row(state.objects, name));
  const Observation observation = state.observation();
  std::mt19937_64 shuffle(nn::derive_seed(seed, kShuffleStream, 0));
  SkillObservation obs;
  obs.policy_state = encode_policy_state(observation, argument_rows_, &shuffle, normalization_);
  obs.dynamics_state = encode_dynamics_state(observation, argument_rows_, normalization_);
  obs.num_object_rows = static_cast<int>(state.objects.size());
  obs.num_argument_rows = static_cast<int>(argument_rows_.size());
  sampler_rng_.seed(nn::derive_seed(seed, kSamplerStream, 0));
  active_ = true;
  return obs;
}

ActionVector DatasetSkillEnvironment::sample_heuristic_action() {
  if (!active_) throw FailedPreconditionError("sample_heuristic_action without a current episode: reset() first");
  return sim::to_action_vector(
      dataset_action(skill_, scene_.scene.snapshot, arguments(), sampler_rng_, action_options(config_)));
}

SkillStepResult DatasetSkillEnvironment::step(const ActionVector& action) {
  if (!active_) throw FailedPreconditionError("step without a current episode: reset() first");
  const sim::Action a = sim::checked_action(action);
  active_ = false;
  sim::Simulator& simulator = scenes_->simulator(call_);
  simulator.restore(scene_.scene.snapshot);
  simulator.set_seed(scene_.scene_seed);
  const sim::PrimitiveResult result = simulator.execute(sim::PrimitiveCall{config_.primitive, arguments(), a});
  SkillStepResult out;
  out.reward = result.success() ? 1.0f : 0.0f;
  out.next_dynamics_state = encode_dynamics_state(result.state.observation(), argument_rows_, normalization_);
  out.failure = sim::failure_text(result);
  return out;
}

}  // namespace stap::data
