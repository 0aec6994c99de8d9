// `stap_eval run`: a local pool over evaluation shards (stap_eval_shards.hpp). The episodes not yet in a complete
// shard of DIR/shards/ are cut into shards of one (task, method) and up to --shard-size instances, run over worker
// processes, and merged into DIR (`stap_eval merge`): the same rows, summary and charts as shards run elsewhere.

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <set>

#include "process_pool.hpp"
#include "progress_bar.hpp"
#include "stap_cli/cli.hpp"
#include "stap_eval_commands.hpp"
#include "stap_eval_options.hpp"
#include "stap_eval_shard_runner.hpp"
#include "stap_planning/planner_presets.hpp"

namespace stap::apps {
namespace {

namespace fs = std::filesystem;

constexpr const char* kAbout = R"(Runs every (instance, task, method) episode not yet in a complete shard of DIR/shards/: generates the
task's scene for the instance, plans with the method (closed loop; the oracle open loop), executes in the
simulator. Each shard (one task and method, up to --shard-size instances) is written atomically when it is
done; interrupt and re-run the same command to resume. Ends by merging every shard of DIR/shards/ into
DIR/episodes.csv and the report, as `stap_eval merge` does.)";

struct Options {
  std::string out;
  EvalWorkOptions work;
  int workers = 2;
  int shard_size = 0;  ///< 0: auto (shard_size_for)
};

struct PlannedShard {
  std::string directory;
  ShardWork work;
};

std::vector<std::string> shard_directories(const fs::path& shards) {
  std::vector<std::string> out;
  if (!fs::is_directory(shards)) return out;
  for (const auto& entry : fs::directory_iterator(shards)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_directory() && name.front() != '.' && name.find(".corrupt.") == std::string::npos) {
      out.push_back(entry.path().string());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Staging directories of this host's runs that died (a run of another host may still be writing its own).
void remove_dead_staging(const fs::path& shards) {
  char host[256] = {};
  gethostname(host, sizeof(host) - 1);
  const std::string marker = std::string(".tmp.") + host + ".";
  for (const auto& entry : fs::directory_iterator(shards)) {
    const std::string name = entry.path().filename().string();
    const std::size_t at = name.rfind(marker);
    if (name.front() != '.' || at == std::string::npos) continue;
    const pid_t pid = static_cast<pid_t>(std::atol(name.c_str() + at + marker.size()));
    if (pid > 0 && ::kill(pid, 0) != 0 && errno == ESRCH) fs::remove_all(entry.path());
  }
}

// The episodes already done: every complete shard's work. A shard that does not read is moved aside (hidden,
// so the merge does not see it) and its episodes are run again.
std::set<EpisodeKey> done_episodes(const fs::path& shards, const std::string& preset) {
  std::set<EpisodeKey> done;
  for (const std::string& d : shard_directories(shards)) {
    try {
      const Shard s = read_shard(d);
      if (s.work.preset != preset) {
        throw cli::UsageError(d + " is a shard of preset " + s.work.preset + ", not " + preset +
                              ": give the same --preset or another --out");
      }
      const std::set<EpisodeKey> keys = work_keys(s.work);
      done.insert(keys.begin(), keys.end());
    } catch (const ShardError& e) {
      const fs::path aside = fs::path(d).parent_path() / ("." + fs::path(d).filename().string() + ".corrupt." +
                                                          std::to_string(::getpid()));
      std::cerr << e.what() << ": moved aside to " << aside.string() << ", its episodes run again\n";
      fs::rename(d, aside);
    }
  }
  return done;
}

// Up to 10 instances a shard, fewer when that would leave a worker idle on a small run (2 shards per worker).
int shard_size_for(const Options& o) {
  if (o.shard_size > 0) return o.shard_size;
  return std::max(1, std::min(10, o.work.instances / (2 * o.workers)));
}

// Block by block of --shard-size instances, every (task, method): an interrupted run has every pair equally far
// along. Within a block the instances not yet done make one shard per contiguous run.
std::vector<PlannedShard> plan_shards(const Options& o, const std::vector<std::string>& tasks,
                                      const std::vector<std::string>& methods, const std::string& preset,
                                      const std::set<EpisodeKey>& done, const fs::path& shards) {
  std::vector<PlannedShard> planned;
  const int end = o.work.first_instance + o.work.instances;
  const int size = shard_size_for(o);
  for (int block = o.work.first_instance; block < end; block += size) {
    const int block_end = std::min(end, block + size);
    for (const std::string& t : tasks) {
      for (const std::string& m : methods) {
        for (int i = block; i < block_end; ++i) {
          if (done.count({t, m, i})) continue;
          int j = i;
          while (j + 1 < block_end && !done.count({t, m, j + 1})) ++j;
          const std::string name = t + "." + m + "." + std::to_string(i) + "-" + std::to_string(j);
          planned.push_back({(shards / name).string(), ShardWork{{t}, {m}, i, j - i + 1, preset}});
          i = j;
        }
      }
    }
  }
  return planned;
}

int eval_run(Options o, const std::string& command_line) {
  EvalWorkOptions& w = o.work;
  if (w.command.empty()) w.command = command_line;
  // Everything that can be refused is checked here, before any worker starts.
  const EvaluationTasks tasks = load_evaluation_tasks(expand_tasks(w.tasks), w.tasks_dir);
  const std::vector<std::string> methods = without_repeats(w.methods);
  const planning::PlannerPreset preset = planning::load_planner_preset(w.preset);
  // Loads every library the methods need; SCOD factors missing from the cache are fitted here, once, before
  // the workers (which would each fit them) start.
  (void)MethodLibraries(w.models, methods, preset, w.scod_cache);
  fs::create_directories(o.out);
  for (const auto& entry : fs::directory_iterator(o.out)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("episodes.w", 0) == 0 && entry.path().extension() == ".csv") {
      throw cli::UsageError(o.out + " holds " + name + " of the earlier layout (rows per worker, no shards); "
                            "`stap_eval report` still reads it: run into another --out");
    }
  }
  const fs::path shards = fs::path(o.out) / "shards";
  fs::create_directories(shards);
  remove_dead_staging(shards);
  const std::set<EpisodeKey> done = done_episodes(shards, preset.name);
  const std::vector<PlannedShard> planned = plan_shards(o, tasks.names, methods, preset.name, done, shards);

  long total = 0;
  for (const PlannedShard& p : planned) total += p.work.instances;
  std::cout << "stap_eval: " << total << " episodes to run (" << done.size() << " already in " << o.out << "), "
            << planned.size() << " shards, " << o.workers << " workers, preset " << preset.name << "\n"
            << std::flush;
  ProgressBar bar;
  long finished = 0;
  const auto started = std::chrono::steady_clock::now();
  ProcessPoolCallbacks callbacks;
  callbacks.work = [&](const WorkerContext& worker) {
    ShardRunner runner(w.models, w.preset, methods, w.threads, tasks, w.scod_cache);
    std::uint32_t index = 0;
    while (worker.next_item(index)) {
      runner.run(planned.at(index).directory, planned.at(index).work, w.command,
                 [&](const EpisodeKey&) { worker.report({static_cast<std::uint32_t>(worker.worker()), index, {1}}); });
    }
    return 0;
  };
  callbacks.on_report = [&](const WorkerReport& r) { finished += r.values[0]; };
  callbacks.tick_seconds = 0.5;
  callbacks.on_tick = [&](bool final) {
    if (w.quiet) return;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    bar.update("episodes", finished, total, elapsed > 0 ? finished / elapsed : 0.0, "", final);
  };
  const int failures =
      planned.empty() ? 0 : run_process_pool(o.workers, static_cast<std::uint32_t>(planned.size()), callbacks);
  if (!w.quiet) bar.finish();
  // Shards of earlier runs over other instances are merged too: DIR is the sum of everything run into it.
  merge_shards(shard_directories(shards), o.out, w.command, /*require_complete_grid=*/false);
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
      program.subcommand("run", "evaluate planners on tasks (resumable, parallel shards), then write the report");
  c.out(o->out, "evaluation directory (created; shards in DIR/shards/)").required();
  add_eval_work_options(c, o->work, "instances per task and method (the reference: 100)");
  c.option("--workers", o->workers, "worker processes").range(1, 64);
  c.option("--shard-size", o->shard_size,
           "instances per shard, the unit of resume (0: up to 10, fewer when a worker would have under 2 shards)")
      .range(0, 1000000);
  c.footer(kAbout);
  c.action([o, command = &c] { return eval_run(*o, command->command_line()); });
}

}  // namespace stap::apps
