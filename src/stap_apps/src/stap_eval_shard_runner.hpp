#pragma once

// Runs the episodes of evaluation shards in one process (`stap_eval shard`, and each worker of `stap_eval run`):
// the skill library, the preset and the scene generators are loaded once and reused shard after shard.

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "method_libraries.hpp"
#include "stap_eval_shards.hpp"
#include "stap_nn/skill_library.hpp"
#include "stap_nn/thread_pool.hpp"
#include "stap_sim/scene_generator.hpp"
#include "stap_sim/task_spec.hpp"

namespace stap::apps {

/// The evaluation's tasks, each given by name or as a file: the specs keyed by the task's own name (what the
/// rows record), and the names in the order given. @throws what sim::load_task throws for an unknown task.
struct EvaluationTasks {
  std::map<std::string, sim::TaskSpec> specs;
  std::vector<std::string> names;
};
EvaluationTasks load_evaluation_tasks(const std::vector<std::string>& tasks, const std::string& tasks_dir);

class ShardRunner {
 public:
  /// Loads the preset and the libraries `methods` plan with (MethodLibraries).
  ShardRunner(const std::string& models, const std::string& preset, const std::vector<std::string>& methods,
              int threads, const EvaluationTasks& tasks, const std::string& scod_cache = "");

  const planning::PlannerPreset& preset() const { return preset_; }

  /// Runs every episode of `work` and installs the shard as `directory` (install_shard); `on_episode` is
  /// called after each episode. Returns install_shard's answer.
  bool run(const std::string& directory, const ShardWork& work, const std::string& command,
           const std::function<void(const EpisodeKey&)>& on_episode = {});

 private:
  const EvaluationTasks& tasks_;
  planning::PlannerPreset preset_;
  MethodLibraries libraries_;
  nn::ThreadPool pool_;
  std::map<std::string, sim::SceneGenerator> generators_;
};

}  // namespace stap::apps
