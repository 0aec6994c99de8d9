// `stap_eval tamp`: the TAMP evaluation (tamp_evaluation.hpp), resumable and sharded by files: shard K of N
// runs the instances i with i mod N = K and appends one row per episode to DIR/episodes.K-of-N.csv (or
// DIR/episodes.csv unsharded), flushed as it goes; a re-run skips the (problem, method, instance) already in
// any DIR/episodes*.csv. Shards may run at once, on one host or several sharing DIR. The report is written
// from every row of DIR at the end (and alone with --report-only).

#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <set>
#include <tuple>

#include "stap_cli/cli.hpp"
#include "stap_eval_commands.hpp"
#include "stap_planning/planner_presets.hpp"
#include "method_libraries.hpp"
#include "tamp_evaluation.hpp"

namespace stap::apps {
namespace {

namespace fs = std::filesystem;

struct Options {
  std::string out;
  std::vector<std::string> problems{"hook_reach_tamp", "constrained_packing_tamp"};
  std::vector<std::string> methods{"greedy", "policy_cem", "ensemble_policy_cem"};
  int instances = 100;
  int first_instance = 0;
  std::string shard;  ///< "K/N"
  bool no_given = false;
  bool report_only = false;
  std::string preset = "cpu";
  std::string models = "models";
  std::string scod_cache;
  std::string pddl_dir;
  int threads = 1;
  std::string command;
};

std::vector<TampRecord> read_all(const fs::path& dir) {
  std::vector<TampRecord> rows;
  if (!fs::is_directory(dir)) return rows;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("episodes", 0) == 0 && e.path().extension() == ".csv") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  for (const fs::path& f : files) {
    for (TampRecord& r : read_tamp_csv(f.string())) rows.push_back(std::move(r));
  }
  return rows;
}

std::pair<int, int> parse_shard(const std::string& text) {
  if (text.empty()) return {0, 1};
  int k = -1, n = 0;
  char slash = 0;
  std::istringstream in(text);
  if (!(in >> k >> slash >> n) || slash != '/' || !in.eof() || n < 1 || k < 0 || k >= n) {
    throw cli::UsageError("--shard " + text + ": expected K/N with 0 <= K < N");
  }
  return {k, n};
}

int eval_tamp(Options o, const std::string& command_line) {
  if (o.command.empty()) o.command = command_line;
  const auto [shard, shards] = parse_shard(o.shard);
  const fs::path dir(o.out);
  if (o.report_only) {
    const std::vector<TampRecord> rows = read_all(dir);
    if (rows.empty()) throw cli::UsageError(o.out + " holds no episodes*.csv rows");
    write_tamp_report(o.out, rows, o.command);
    std::cout << "stap_eval tamp: report of " << rows.size() << " episodes in " << o.out << "\n";
    return 0;
  }
  // Everything that can be refused, before the first episode.
  std::vector<task_planner_server::TampProblem> problems;
  for (const std::string& p : o.problems) problems.push_back(task_planner_server::load_tamp_problem(p, o.pddl_dir));
  const planning::PlannerPreset preset = planning::load_planner_preset(o.preset);
  const MethodLibraries libraries(o.models, o.methods, preset, o.scod_cache);
  nn::ThreadPool pool(o.threads);

  fs::create_directories(dir);
  std::set<std::tuple<std::string, std::string, int>> done;
  for (const TampRecord& r : read_all(dir)) done.insert({r.problem, r.method, r.instance});
  const fs::path rows_file =
      dir / (shards == 1 ? std::string("episodes.csv")
                         : "episodes." + std::to_string(shard) + "-of-" + std::to_string(shards) + ".csv");
  const bool fresh = !fs::exists(rows_file) || fs::file_size(rows_file) == 0;
  std::ofstream rows(rows_file, std::ios::app);
  if (!rows) throw std::runtime_error("cannot write " + rows_file.string());
  if (fresh) rows << tamp_csv_header() << "\n" << std::flush;
  int ran = 0;
  for (int i = o.first_instance; i < o.first_instance + o.instances; ++i) {
    if (i % shards != shard) continue;
    for (const auto& problem : problems) {
      for (const std::string& method : o.methods) {
        if (done.count({problem.name, method, i})) continue;
        try {
          const EvaluationContext context{&libraries.library(method), preset, &pool};
          const TampRecord r = run_tamp_episode(problem, method, i, !o.no_given, context);
          rows << to_csv_row(r) << "\n" << std::flush;
          ++ran;
          std::cout << problem.name << " " << method << " instance " << i << ": chosen " << r.chosen << " of "
                    << r.candidates << ", success " << r.success << ", given " << r.given_success << ", "
                    << r.wall_time_s << " s\n" << std::flush;
        } catch (const sim::SceneGenerationError& e) {
          std::cerr << problem.name << " instance " << i << ": " << e.what() << "\n";
        }
      }
    }
  }
  rows.close();
  write_tamp_report(o.out, read_all(dir), o.command);
  std::cout << "stap_eval tamp: " << ran << " episodes run, " << done.size() << " were done; report in " << o.out << "\n";
  return 0;
}

}  // namespace

void add_eval_tamp_command(cli::Command& program) {
  auto o = std::make_shared<Options>();
  cli::Command& c = program.subcommand(
      "tamp", "the TAMP evaluation: skeletons from a goal, every one planned, the best executed (resumable, sharded)");
  c.out(o->out, "evaluation directory (episodes*.csv, summary.csv, summary.md, task_success.png)").required();
  c.option("--problems", o->problems, "TAMP problems of config/pddl (comma-separated)").delimiter(',').value_name("LIST");
  c.option("--methods", o->methods, "methods (comma-separated)")
      .delimiter(',')
      .choices({"greedy", "policy_cem", "ensemble_policy_cem", "scod_policy_cem"});
  c.option("--instances", o->instances, "instances per problem and method (the reference: 100)").range(1, 1000000);
  c.option("--first-instance", o->first_instance, "first instance; instance i uses scene seed i").range(0, 1e9);
  c.option("--shard", o->shard, "run the instances i with i mod N = K only (rows in DIR/episodes.K-of-N.csv)")
      .value_name("K/N");
  c.flag("--no-given", o->no_given, "skip the paired run of the correct skeleton given");
  c.flag("--report-only", o->report_only, "only write the report from DIR's rows");
  c.option("--preset", o->preset, "planner preset: cpu or paper, or a .yaml file").value_name("NAME|FILE");
  c.option("--models", o->models, "skill library directory").env("STAP_MODELS_DIR").value_name("DIR");
  c.option("--scod-cache", o->scod_cache, "SCOD factor cache of scod_policy_cem (empty: the default)")
      .value_name("DIR");
  c.option("--pddl-dir", o->pddl_dir, "TAMP problems and domains (empty: the usual search)").value_name("DIR");
  c.threads(o->threads, "rollout threads");
  c.option("--command", o->command, "the command recorded in the report (empty: this command line)").value_name("TEXT");
  c.action([o, command = &c] { return eval_tamp(*o, command->command_line()); });
}

}  // namespace stap::apps
