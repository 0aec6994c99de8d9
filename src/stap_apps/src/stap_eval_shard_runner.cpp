#include "stap_eval_shard_runner.hpp"

#include <iostream>

#include "stap_planning/planner_presets.hpp"

namespace stap::apps {

EvaluationTasks load_evaluation_tasks(const std::vector<std::string>& tasks, const std::string& tasks_dir) {
  EvaluationTasks out;
  for (const std::string& t : tasks) {
    sim::TaskSpec spec = sim::load_task(t, tasks_dir);
    if (out.specs.count(spec.name)) continue;  // given twice
    out.names.push_back(spec.name);
    out.specs.emplace(spec.name, std::move(spec));
  }
  return out;
}

ShardRunner::ShardRunner(const std::string& models, const std::string& preset, const std::vector<std::string>& methods,
                         int threads, const EvaluationTasks& tasks, const std::string& scod_cache)
    : tasks_(tasks),
      preset_(planning::load_planner_preset(preset)),
      libraries_(models, methods, preset_, scod_cache),
      pool_(threads) {}

bool ShardRunner::run(const std::string& directory, const ShardWork& work, const std::string& command,
                      const std::function<void(const EpisodeKey&)>& on_episode) {
  std::vector<EpisodeRecord> records;
  std::vector<SkippedEpisode> skipped;
  // Instance-major, as the rows of one instance share its scene seed.
  for (int i = work.first_instance; i < work.first_instance + work.instances; ++i) {
    for (const std::string& task : work.tasks) {
      auto g = generators_.find(task);
      if (g == generators_.end()) g = generators_.emplace(task, sim::SceneGenerator(tasks_.specs.at(task))).first;
      for (const std::string& method : work.methods) {
        try {
          const EvaluationContext context{&libraries_.library(method), preset_, &pool_};
          records.push_back(run_episode(g->second, method, i, context));
        } catch (const sim::SceneGenerationError& e) {
          std::cerr << directory << ": " << task << " instance " << i << ": " << e.what() << "\n";
          skipped.push_back({task, method, i, e.what()});
        }
        if (on_episode) on_episode({task, method, i});
      }
    }
  }
  return install_shard(directory, work, std::move(records), skipped, command);
}

}  // namespace stap::apps
