#pragma once

// The options that name an evaluation's work, shared by `stap_eval run` and `stap_eval shard`.

#include <string>
#include <vector>

#include "stap_cli/cli.hpp"

namespace stap::apps {

/// The nine evaluation tasks of the reference (`--tasks all`).
const std::vector<std::string>& evaluation_tasks();

struct EvalWorkOptions {
  std::vector<std::string> tasks = evaluation_tasks();
  std::vector<std::string> methods{"policy_cem"};
  int instances = 100;
  int first_instance = 0;
  std::string preset = "cpu";
  std::string models = "models";
  std::string scod_cache;  ///< "" = nn::default_scod_cache_directory()
  int threads = 1;
  std::string tasks_dir;
  std::string command;
  bool quiet = false;
};

/// --tasks, --methods, --instances, --first-instance, --preset, --models, --scod-cache, --threads, --tasks-dir, --command,
/// --quiet on `c`; `instances_help` says what --instances counts there.
void add_eval_work_options(cli::Command& c, EvalWorkOptions& o, const std::string& instances_help);

/// `--tasks all` expanded.
std::vector<std::string> expand_tasks(const std::vector<std::string>& tasks);

/// `names` in their order, each once (a method given twice runs once).
std::vector<std::string> without_repeats(const std::vector<std::string>& names);

}  // namespace stap::apps
