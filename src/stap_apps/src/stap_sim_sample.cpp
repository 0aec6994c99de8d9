// `stap_sim sample`: generates scenes for tasks over a seed range and reports, per task, the generation rate,
// the rejection rate and which predicates (or physical checks) rejected attempts. Exit status 1 if any seed
// of any task failed, 2 for bad usage.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "stap_cli/cli.hpp"
#include "stap_sim/scene_generator.hpp"
#include "stap_sim/task_spec.hpp"
#include "stap_sim_commands.hpp"

namespace stap::apps {
namespace {

constexpr const char* kAbout = R"(Generates a scene for every seed of the range with the task's initial-state predicates satisfied (seeded
rejection sampling, settled in the simulator) and prints per task: seeds that succeeded, scenes per second,
the rejection rate (rejected attempts / attempts) and the rejections per predicate.)";

constexpr const char* kExitStatus = R"(Exit status: 0 when every seed of every task gave a scene, 1 otherwise (or when a task cannot be loaded),
2 for bad usage.)";

struct Options {
  std::vector<std::string> tasks;
  bool all = false;
  cli::SeedRange seeds{0, 100};
  std::string tasks_dir;
  int max_attempts = sim::SceneGeneratorOptions{}.max_attempts;
  bool home_start = false;
  bool no_settle = false;
  bool verbose = false;
};

std::string counts_text(const sim::RejectionCounts& counts) {
  std::vector<std::pair<std::string, long>> ranked(counts.begin(), counts.end());
  std::stable_sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
  std::string out;
  for (const auto& [key, n] : ranked) out += (out.empty() ? "" : ", ") + key + " " + std::to_string(n);
  return out.empty() ? "none" : out;
}

struct TaskReport {
  std::string name;
  long seeds = 0;
  long failed = 0;
  sim::GenerationStats stats;
};

TaskReport run_task(const sim::TaskSpec& spec, const Options& o) {
  sim::SceneGeneratorOptions options;
  options.max_attempts = o.max_attempts;
  options.random_robot_start = !o.home_start;
  options.settle = !o.no_settle;
  sim::SceneGenerator generator(spec, options);
  TaskReport report;
  report.name = spec.name;
  for (std::uint64_t seed = o.seeds.first; seed < o.seeds.last; ++seed) {
    ++report.seeds;
    try {
      const sim::GeneratedScene scene = generator.generate(seed);
      report.stats.merge(scene.stats);
      if (o.verbose) {
        std::string objects;
        for (const SceneObject& so : scene.objects) {
          const std::string& object = scene.catalogue.at(so.name);
          objects += (objects.empty() ? "" : " ") + (so.name == object ? so.name : so.name + "=" + object);
        }
        std::printf("  %-22s seed %-6llu %3d attempt%s  variant %d  %s%s%s\n", spec.name.c_str(),
                    static_cast<unsigned long long>(seed), scene.attempts, scene.attempts == 1 ? " " : "s", scene.variant,
                    objects.c_str(), scene.snapshot.holding() ? "  holding " : "",
                    scene.snapshot.held_object.c_str());
      }
    } catch (const sim::SceneGenerationError& e) {
      ++report.failed;
      report.stats.merge(e.stats());
      std::printf("  %-22s seed %-6llu FAILED: %s\n", spec.name.c_str(), static_cast<unsigned long long>(seed), e.what());
    }
    std::fflush(stdout);
  }
  return report;
}

void print_report(const TaskReport& r, bool verbose) {
  const double rate = r.stats.seconds > 0 ? static_cast<double>(r.seeds - r.failed) / r.stats.seconds : 0.0;
  const double rejection = r.stats.attempts > 0 ? static_cast<double>(r.stats.rejections) / r.stats.attempts : 0.0;
  std::printf("%-22s %4ld/%-4ld seeds  %7.2f scenes/s  rejection rate %.3f (%ld of %ld attempts)\n", r.name.c_str(),
              r.seeds - r.failed, r.seeds, rate, rejection, r.stats.rejections, r.stats.attempts);
  std::printf("%-22s rejections by predicate: %s\n", "", counts_text(r.stats.by_predicate()).c_str());
  if (verbose) std::printf("%-22s rejections by grounded predicate: %s\n", "", counts_text(r.stats.reasons).c_str());
  std::fflush(stdout);
}

int sample(const Options& o) {
  if (o.all == !o.tasks.empty()) throw cli::UsageError("give --task NAME (one or more) or --all");
  std::vector<sim::TaskSpec> specs;
  try {
    const std::filesystem::path dir = o.tasks_dir.empty() ? std::filesystem::path() : std::filesystem::path(o.tasks_dir);
    if (o.all) {
      for (const std::string& name : sim::list_tasks(dir)) specs.push_back(sim::load_task(name, dir));
      std::printf("tasks directory: %s\n", sim::resolve_tasks_dir(dir).string().c_str());
    } else {
      for (const std::string& name : o.tasks) specs.push_back(sim::load_task(name, dir));
    }
  } catch (const std::exception& e) {
    std::cerr << "stap_sim sample: " << e.what() << "\n";
    return cli::kExitFailure;
  }
  std::printf("seeds %llu:%llu (%llu per task)%s%s\n", static_cast<unsigned long long>(o.seeds.first),
              static_cast<unsigned long long>(o.seeds.last), static_cast<unsigned long long>(o.seeds.size()),
              o.home_start ? ", arm starts at home" : "", o.no_settle ? ", no settling" : "");
  long failed_tasks = 0;
  TaskReport total;
  total.name = "all";
  for (const sim::TaskSpec& spec : specs) {
    TaskReport r;
    try {
      r = run_task(spec, o);
    } catch (const std::exception& e) {
      std::printf("%-22s ERROR: %s\n", spec.name.c_str(), e.what());
      ++failed_tasks;
      continue;
    }
    print_report(r, o.verbose);
    if (r.failed > 0) ++failed_tasks;
    total.seeds += r.seeds;
    total.failed += r.failed;
    total.stats.merge(r.stats);
  }
  if (specs.size() > 1) print_report(total, false);
  if (failed_tasks > 0) {
    std::printf("%ld of %zu tasks had failing seeds\n", failed_tasks, specs.size());
    return cli::kExitFailure;
  }
  return cli::kExitSuccess;
}

}  // namespace

void add_sample_command(cli::Command& program) {
  auto o = std::make_shared<Options>();
  cli::Command& c =
      program.subcommand("sample", "generate scenes for tasks over a seed range; report rates and rejections");
  c.option("--task", o->tasks, "a task or training distribution (repeatable); or a path to a .yaml file")
      .value_name("NAME");
  c.flag("--all", o->all, "every task file of the tasks directory");
  c.seeds(o->seeds, "seeds A to B-1; N alone is seed N");
  c.option("--tasks-dir", o->tasks_dir,
           "where the task files are (empty: $STAP_TASKS_DIR, the installed share/stap_sim/tasks, then the source "
           "tree's config/tasks)")
      .value_name("DIR");
  c.option("--max-attempts", o->max_attempts, "attempts per seed before it fails").range(1, 1000000);
  c.flag("--home-start", o->home_start, "start the arm at home instead of a random top-down pose");
  c.flag("--no-settle", o->no_settle, "geometric sampling only: no physics settling and no physical checks");
  c.flag("-v,--verbose", o->verbose,
         "one line per seed (attempts, variant, objects) and the rejections per grounded predicate");
  c.footer(std::string(kAbout) + "\n\n" + kExitStatus);
  c.action([o] { return sample(*o); });
}

}  // namespace stap::apps
