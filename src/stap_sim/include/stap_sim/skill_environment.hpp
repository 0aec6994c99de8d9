#pragma once

/// @file
/// The simulator-backed stap::SkillEnvironment (DESIGN §5): one skill trained on its per-skill training
/// distribution (config/tasks/train_<skill>.yaml, reference §5.1).
///
/// An episode: reset(seed) generates a scene of the distribution with SceneGenerator (the object in hand
/// already grasped for Place/Pull/Push), reads the skill's call from the scene's one-step skeleton and encodes
/// the policy state Γ (other objects shuffled) and the dynamics state; step(action) restores that scene in
/// the Simulator, executes the primitive and returns its binary reward and the next dynamics state.
///
/// Determinism: every random draw of an episode derives from its seed — the scene (SceneGenerator), the
/// shuffle, the heuristic sampler and ODE's generator — so a seed replays the same episode, bit for bit,
/// in one build. Not thread-safe (the Simulator is not; ODE's generator is process-global).

#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "stap_core/config.hpp"
#include "stap_core/environment.hpp"
#include "stap_sim/heuristics.hpp"
#include "stap_sim/primitive.hpp"
#include "stap_sim/scene_generator.hpp"
#include "stap_sim/simulation_config.hpp"

namespace stap::sim {

struct SkillEnvironmentConfig {
  /// "pick", "place", "pull" or "push".
  std::string skill = "pick";
  /// Task file of the training distribution; "" for "train_<skill>".
  std::string task;
  /// Directory of the task files; "" resolves it as task_spec.hpp says.
  std::string tasks_dir;
  /// "head" (the default SimulationConfig, HEAD normalisation) or "paper_era" (SimulationConfig::paper_era(),
  /// paper-era normalisation and box sizes). Model files record it.
  std::string simulator_preset = "head";
  /// Re-shuffle the non-argument objects of the policy state on every reset (the reference encoder).
  bool shuffle_other_objects = true;
  /// The reference training sampler (heuristics.hpp).
  double heuristic_probability = 0.9;
  double heuristic_noise = 0.05;
  /// A seed whose scene cannot be generated is replaced by derived seeds, at most this many times.
  int scene_retries = 5;
  SceneGeneratorOptions scene;

  template <class Archive>
  void serialize(Archive& a) {
    using stap::config::Choices;
    using stap::config::Range;
    a.field("skill", skill, "the skill trained", Choices{"pick", "place", "pull", "push"});
    a.field("task", task, "task file of the training distribution (empty: train_<skill>)");
    a.field("tasks_dir", tasks_dir, "directory of the task files (empty: the default search)");
    a.field("simulator_preset", simulator_preset, "simulator and normalisation preset", Choices{"head", "paper_era"});
    a.field("shuffle_other_objects", shuffle_other_objects, "shuffle the non-argument objects of the policy state");
    a.field("heuristic_probability", heuristic_probability, "probability of the heuristic action in the sampler",
            Range{0.0, 1.0});
    a.field("heuristic_noise", heuristic_noise, "Gaussian noise on the heuristic action (normalised units)",
            Range{0.0, 2.0});
    a.field("scene_retries", scene_retries, "derived seeds tried when a scene cannot be generated", Range{0, 1000});
    a.field("scene", scene, "scene generator options");
  }
};

/// Wall-clock time spent by an environment, for throughput reports.
struct SkillEnvironmentTiming {
  long resets = 0;
  long steps = 0;
  double reset_seconds = 0.0;  ///< scene generation and encoding
  double step_seconds = 0.0;   ///< restoring and executing the primitive
};

class SimulatedSkillEnvironment : public SkillEnvironment {
 public:
  /// Loads the task and builds the scene generator and simulator.
  /// @throws stap::ConfigError for a bad config or a task whose skeleton is not one call of `skill`;
  ///         stap::NotFoundError / TaskSpecError for a missing or invalid task file.
  explicit SimulatedSkillEnvironment(SkillEnvironmentConfig config);
  ~SimulatedSkillEnvironment() override;

  SkillEnvironmentInfo info() const override;
  /// @throws SceneGenerationError when neither the seed nor its scene_retries replacements give a scene.
  SkillObservation reset(std::uint64_t seed) override;
  ActionVector sample_heuristic_action() override;
  SkillStepResult step(const ActionVector& action) override;

  const SkillEnvironmentConfig& config() const { return config_; }
  Skill skill() const { return skill_; }
  /// The current (or last) episode's scene and its primitive call's arguments.
  /// @throws stap::FailedPreconditionError before the first reset().
  const GeneratedScene& scene() const;
  const std::vector<std::string>& arguments() const { return arguments_; }
  /// The last step's full result (failure reason, timing).
  const PrimitiveResult& last_result() const { return last_result_; }
  const SkillEnvironmentTiming& timing() const { return timing_; }

 private:
  SkillEnvironmentConfig config_;
  Skill skill_ = Skill::kPick;
  SimulationConfig simulation_;
  NormalizationTable normalization_;
  std::unique_ptr<SceneGenerator> generator_;
  bool has_scene_ = false;
  bool active_ = false;
  std::uint64_t episode_seed_ = 0;
  GeneratedScene scene_;
  std::vector<std::string> arguments_;
  std::vector<int> argument_rows_;
  std::mt19937_64 sampler_rng_;
  PrimitiveResult last_result_;
  SkillEnvironmentTiming timing_;
};

}  // namespace stap::sim
