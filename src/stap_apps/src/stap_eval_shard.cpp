// `stap_eval shard --out DIR ...`: one evaluation shard (stap_eval_shards.hpp) in this process; the unit a batch
// engine (SLURM array task, GNU parallel job) runs.

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "stap_cli/cli.hpp"
#include "stap_eval_commands.hpp"
#include "stap_eval_options.hpp"
#include "stap_eval_shard_runner.hpp"
#include "stap_planning/planner_presets.hpp"

namespace stap::apps {

namespace fs = std::filesystem;

namespace {

constexpr const char* kAbout = R"(Runs every (task, method, instance) episode of the shard in this process and writes DIR/episodes.csv
(sorted by task, method, instance) and DIR/shard.json (the completion marker), staged beside DIR and renamed
into place: DIR is either absent or complete. A complete DIR of the same work is not redone (exit 0); two
runs at once are safe (the first to finish wins). Merge shards with `stap_eval merge`.)";

struct ShardOptions {
  std::string out;
  EvalWorkOptions work;
};

// A directory that is neither absent, empty, nor made of shard files is someone else's: refuse to move it aside.
bool foreign_directory(const fs::path& dir) {
  if (!fs::is_directory(dir)) return fs::exists(dir);
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name != kShardMarker && name != kShardEpisodes) return true;
  }
  return false;
}

int eval_shard(ShardOptions o, const std::string& command_line) {
  EvalWorkOptions& w = o.work;
  const EvaluationTasks tasks = load_evaluation_tasks(expand_tasks(w.tasks), w.tasks_dir);
  const std::vector<std::string> methods = without_repeats(w.methods);
  ShardWork work{tasks.names, methods, w.first_instance, w.instances,
                 planning::load_planner_preset(w.preset).name};
  if (fs::exists(fs::path(o.out) / kShardMarker)) {
    std::optional<Shard> done;
    try {
      done = read_shard(o.out);
    } catch (const ShardError& e) {
      std::cerr << e.what() << ": running it again\n";
    }
    if (done && !same_work(done->work, work)) {
      throw ShardError("shard " + o.out + " already holds other work: give another --out");
    }
    if (done) {
      std::cout << "shard " << o.out << " is complete (" << done->records.size() << " rows): nothing to do\n";
      return cli::kExitSuccess;
    }
  } else if (foreign_directory(o.out)) {
    throw cli::UsageError("--out " + o.out + " exists and holds files that are not a shard's");
  }
  ShardRunner runner(w.models, w.preset, methods, w.threads, tasks, w.scod_cache);
  const long total = static_cast<long>(work_keys(work).size());
  long finished = 0;
  const auto started = std::chrono::steady_clock::now();
  const bool installed = runner.run(o.out, work, w.command.empty() ? command_line : w.command, [&](const EpisodeKey&) {
    ++finished;
    if (!w.quiet) std::cerr << "\r" << o.out << ": " << finished << "/" << total << " episodes" << std::flush;
  });
  if (!w.quiet) std::cerr << "\n";
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  std::cout << "shard " << o.out << ": " << total << " episodes in " << seconds << " s"
            << (installed ? "" : " (another run of it finished first: its result is kept)") << "\n";
  return cli::kExitSuccess;
}

}  // namespace

void add_eval_shard_command(cli::Command& program) {
  auto o = std::make_shared<ShardOptions>();
  cli::Command& c = program.subcommand("shard", "run one evaluation shard in this process (idempotent, atomic)");
  c.out(o->out, "the shard directory (staged beside it, then renamed into place)").required();
  add_eval_work_options(c, o->work, "instances of the shard, from --first-instance");
  c.footer(kAbout);
  c.action([o, command = &c] { return eval_shard(*o, command->command_line()); });
}

}  // namespace stap::apps
