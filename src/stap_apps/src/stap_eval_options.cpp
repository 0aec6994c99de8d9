#include "stap_eval_options.hpp"

#include <algorithm>

#include "stap_planning/planner_presets.hpp"

namespace stap::apps {

const std::vector<std::string>& evaluation_tasks() {
  static const std::vector<std::string> tasks{
      "hook_reach_1",          "hook_reach_2",          "hook_reach_3",          "constrained_packing_1",
      "constrained_packing_2", "constrained_packing_3", "rearrangement_push_1", "rearrangement_push_2",
      "rearrangement_push_3"};
  return tasks;
}

std::vector<std::string> expand_tasks(const std::vector<std::string>& tasks) {
  return tasks == std::vector<std::string>{"all"} ? evaluation_tasks() : tasks;
}

std::vector<std::string> without_repeats(const std::vector<std::string>& names) {
  std::vector<std::string> out;
  for (const std::string& n : names) {
    if (std::find(out.begin(), out.end(), n) == out.end()) out.push_back(n);
  }
  return out;
}

void add_eval_work_options(cli::Command& c, EvalWorkOptions& o, const std::string& instances_help) {
  c.option("--tasks", o.tasks, "task names (comma-separated or repeated), or all").delimiter(',').value_name("LIST");
  c.option("--methods", o.methods, "methods (comma-separated or repeated)")
      .delimiter(',')
      .choices(planning::planner_methods());
  c.option("--instances", o.instances, instances_help).range(1, 1000000);
  c.option("--first-instance", o.first_instance, "first instance; instance i uses scene seed i").range(0, 1e9);
  c.option("--preset", o.preset, "planner preset: cpu or paper, or a .yaml file").value_name("NAME|FILE");
  c.option("--models", o.models, "skill library directory").env("STAP_MODELS_DIR").value_name("DIR");
  c.option("--scod-cache", o.scod_cache,
           "SCOD factor cache of scod_policy_cem (empty: $STAP_SCOD_CACHE, $XDG_CACHE_HOME/stap/scod, ~/.cache/stap/scod)")
      .value_name("DIR");
  c.threads(o.threads, "rollout threads per process");
  c.option("--tasks-dir", o.tasks_dir, "where the task files are (empty: the usual search)").value_name("DIR");
  c.option("--command", o.command, "the command recorded for the result (empty: this command line)")
      .value_name("TEXT");
  c.quiet(o.quiet);
}

}  // namespace stap::apps
