// `stap_eval run`: evaluates planners on tasks, episode by episode, over worker processes; resumable (rows
// already in DIR/episodes*.csv are skipped); ends with the report (stap_eval_report.cpp).

#include <chrono>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <tuple>

#include "stap_cli/cli.hpp"
#include "evaluation.hpp"
#include "process_pool.hpp"
#include "progress_bar.hpp"
#include "stap_eval_commands.hpp"
#include "stap_eval_report.hpp"

namespace stap::apps {
namespace {

constexpr const char* kAbout = R"(Runs every (instance, task, method) episode not yet in DIR: generates the task's scene for the instance,
plans with the method (closed loop; the oracle open loop), executes in the simulator, appends one row to
DIR/episodes.w<worker>.csv. Interrupt and re-run the same command to resume. Ends with `stap_eval report DIR`.)";

const std::vector<std::string> kEvaluationTasks{
    "hook_reach_1",          "hook_reach_2",          "hook_reach_3",          "constrained_packing_1",
    "constrained_packing_2", "constrained_packing_3", "rearrangement_push_1", "rearrangement_push_2",
    "rearrangement_push_3"};

struct Options {
  std::string out;
  std::vector<std::string> tasks = kEvaluationTasks;
  std::vector<std::string> methods{"policy_cem"};
  int instances = 100;
  int first_instance = 0;
  std::string preset = "cpu";
  std::string models = "models";
  int workers = 2;
  int threads = 1;
  std::string tasks_dir;
  std::string command;
  bool quiet = false;
};

using Key = std::tuple<std::string, std::string, int>;

struct Item {
  std::string task;
  std::string method;
  int instance;
};

// One worker process: runs the items it takes from the pool's queue and appends their rows to its own file.
int run_worker(const Options& o, const std::vector<Item>& items, const WorkerContext& worker,
               const std::map<std::string, sim::TaskSpec>& tasks) {
  nn::SkillLibraryOptions library_options;
  planning::PlannerPreset preset = planning::load_planner_preset(o.preset);
  for (const std::string& m : o.methods) {
    if (planning::method_needs_uncertainty(m, preset)) library_options.uncertainty = nn::LibraryUncertainty::kEnsemble;
  }
  const std::unique_ptr<nn::SkillLibrary> library = nn::SkillLibrary::load(o.models, library_options);
  nn::ThreadPool pool(o.threads);
  EvaluationContext context{library.get(), preset, &pool};
  std::map<std::string, sim::SceneGenerator> generators;
  const std::string path =
      (std::filesystem::path(o.out) / ("episodes.w" + std::to_string(worker.worker()) + ".csv")).string();
  const bool fresh = !std::filesystem::exists(path);
  std::ofstream out(path, std::ios::app);
  if (fresh) out << episode_csv_header() << '\n' << std::flush;
  std::uint32_t index = 0;
  while (worker.next_item(index)) {
    const Item& item = items.at(index);
    auto g = generators.find(item.task);
    if (g == generators.end()) g = generators.emplace(item.task, sim::SceneGenerator(tasks.at(item.task))).first;
    try {
      out << to_csv_row(run_episode(g->second, item.method, item.instance, context)) << '\n' << std::flush;
    } catch (const sim::SceneGenerationError& e) {
      std::cerr << "worker " << worker.worker() << ": " << item.task << " instance " << item.instance << ": " << e.what() << "\n";
    }
  }
  return 0;
}

long count_rows(const std::string& directory) {
  long rows = 0;
  for (const auto& entry : std::filesystem::directory_iterator(directory)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("episodes", 0) != 0 || entry.path().extension() != ".csv") continue;
    std::ifstream in(entry.path());
    std::string line;
    while (std::getline(in, line)) rows += (!line.empty() && line.rfind("task,", 0) != 0) ? 1 : 0;
  }
  return rows;
}

int eval_run(Options o, const std::string& command_line) {
  if (o.tasks == std::vector<std::string>{"all"}) o.tasks = kEvaluationTasks;
  if (o.command.empty()) o.command = command_line;
  std::filesystem::create_directories(o.out);
  // Everything that can be refused is checked here, before any worker starts.
  // Keyed by the task's own name (a task may be given as a path), which is what the rows record.
  std::map<std::string, sim::TaskSpec> tasks;
  std::vector<std::string> task_names;
  for (const std::string& t : o.tasks) {
    sim::TaskSpec spec = sim::load_task(t, o.tasks_dir);
    task_names.push_back(spec.name);
    tasks.emplace(spec.name, std::move(spec));
  }
  const planning::PlannerPreset preset = planning::load_planner_preset(o.preset);
  nn::SkillLibrary::load(o.models);
  {
    std::ofstream(std::filesystem::path(o.out) / "command.txt") << o.command << '\n';
  }

  std::set<Key> done;
  for (const EpisodeRecord& r : read_evaluation_directory(o.out)) done.insert({r.task, r.method, r.instance});
  std::vector<Item> items;  // instance-major: an interrupted run has every (task, method) equally far along
  for (int i = o.first_instance; i < o.first_instance + o.instances; ++i) {
    for (const std::string& t : task_names) {
      for (const std::string& m : o.methods) {
        if (!done.count({t, m, i})) items.push_back({t, m, i});
      }
    }
  }
  const long total = static_cast<long>(items.size());
  std::cout << "stap_eval: " << total << " episodes to run (" << done.size() << " already in " << o.out << "), "
            << o.workers << " workers, preset " << preset.name << "\n"
            << std::flush;
  const long before = count_rows(o.out);
  ProgressBar bar;
  const auto started = std::chrono::steady_clock::now();
  ProcessPoolCallbacks callbacks;
  callbacks.work = [&](const WorkerContext& worker) { return run_worker(o, items, worker, tasks); };
  callbacks.tick_seconds = 0.5;
  callbacks.on_tick = [&](bool final) {
    if (o.quiet) return;
    const long finished = count_rows(o.out) - before;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    bar.update("episodes", finished, total, elapsed > 0 ? finished / elapsed : 0.0, "", final);
  };
  const int failures = total > 0 ? run_process_pool(o.workers, static_cast<std::uint32_t>(total), callbacks) : 0;
  if (!o.quiet) bar.finish();
  write_evaluation_report(o.out, o.command);
  if (failures > 0) {
    std::cerr << failures << " worker(s) failed; re-run the same command to resume\n";
    return 1;
  }
  return 0;
}

}  // namespace

void add_eval_run_command(cli::Command& program) {
  auto o = std::make_shared<Options>();
  cli::Command& c =
      program.subcommand("run", "evaluate planners on tasks (resumable, parallel), then write the report");
  c.out(o->out, "evaluation directory (created)").required();
  c.option("--tasks", o->tasks, "task names (comma-separated or repeated), or all").delimiter(',').value_name("LIST");
  c.option("--methods", o->methods, "methods (comma-separated or repeated)")
      .delimiter(',')
      .choices(planning::planner_methods());
  c.option("--instances", o->instances, "instances per task and method (the reference: 100)").range(1, 1000000);
  c.option("--first-instance", o->first_instance, "first instance; instance i uses scene seed i").range(0, 1e9);
  c.option("--preset", o->preset, "planner preset: cpu or paper, or a .yaml file").value_name("NAME|FILE");
  c.option("--models", o->models, "skill library directory").env("STAP_MODELS_DIR").value_name("DIR");
  c.option("--workers", o->workers, "worker processes").range(1, 64);
  c.threads(o->threads, "rollout threads per worker");
  c.option("--tasks-dir", o->tasks_dir, "where the task files are (empty: the usual search)").value_name("DIR");
  c.option("--command", o->command, "the command summary.md names (empty: this command line)").value_name("TEXT");
  c.quiet(o->quiet);
  c.footer(kAbout);
  c.action([o, command = &c] { return eval_run(*o, command->command_line()); });
}

}  // namespace stap::apps
