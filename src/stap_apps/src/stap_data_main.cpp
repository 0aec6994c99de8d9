// stap_data: labelled-execution datasets of the primitives (issue "The dataset pipeline").
//
//   stap_data generate PRIMITIVE [--out DIR] [--shards A:B] [--shard-size N] [--workers N] ...
//   stap_data summary PRIMITIVE [--data DIR] [--verify]
//   stap_data evaluate PRIMITIVE --library NAME=DIR... [--distribution dataset|training] [--episodes N] ...
//   stap_data evaluation-report DIR

#include "stap_cli/this_build.hpp"
#include "stap_data_commands.hpp"

int main(int argc, char** argv) {
  using stap::apps::DataGenerateOptions;
  using stap::apps::DataSummaryOptions;
  stap::cli::Program program("stap_data", "Labelled-execution datasets of the primitives.", STAP_THIS_BUILD);
  const std::vector<std::string> primitives{"pick", "place", "pull", "push"};

  DataGenerateOptions g;
  stap::cli::Command& generate = program.subcommand(
      "generate", "execute sampled calls in the simulator and write balanced shards (resumable)");
  generate.option("primitive", g.primitive, "pick, place, pull or push").required().choices(primitives);
  generate.out(g.out, "data directory: shards go to DIR/PRIMITIVE/");
  generate.option("--shards", g.shards, "shard indices A:B (A to B-1)");
  generate.option("--shard-size", g.shard_size, "kept samples per shard (reference: 50000)").range(1, 1e7);
  generate.option("--max-failure-fraction", g.max_failure_fraction,
                  "share of a shard that may be failures; later failures are dropped").range(0, 1);
  generate.seed(g.seed, "dataset seed (shard k hashes it with k)");
  generate.option("--workers", g.workers, "worker processes (one shard each at a time)").range(1, 64);
  generate.option("--config", g.config, "YAML file of generator settings (keys as in the shard manifests)")
      .existing_file();
  generate.option("--set", g.set, "KEY=VALUE of a generator setting, e.g. scene.max_attempts=200 (repeatable)");
  generate.quiet(g.quiet);
  generate.action([&] { return stap::apps::data_generate(g); });

  DataSummaryOptions s;
  stap::cli::Command& summary =
      program.subcommand("summary", "per call type: executions, success rate, failure reasons");
  summary.option("primitive", s.primitive, "pick, place, pull or push").required().choices(primitives);
  summary.option("--data", s.data, "data directory (holds PRIMITIVE/shard_*)");
  summary.flag("--verify", s.verify, "read every shard in full (checksums, labels) and name any bad file");
  summary.action([&] { return stap::apps::data_summary(s); });

  stap::apps::DataEvaluateOptions e;
  stap::cli::Command& evaluate = program.subcommand(
      "evaluate", "skill libraries on the same held-out episodes: success overall and on the feasible subset, "
                  "critic calibration (resumable)");
  evaluate.option("primitive", e.primitive, "pick, place, pull or push").required().choices(primitives);
  evaluate.option("--library", e.libraries, "NAME=DIR: a skill library to measure (repeatable)").required();
  evaluate.option("--distribution", e.distribution,
                  "dataset: the dataset pipeline's symbolic states; training: config/tasks/train_PRIMITIVE.yaml")
      .choices({"dataset", "training"});
  evaluate.option("--episodes", e.episodes, "held-out episodes").range(1, 1e7);
  evaluate.option("--search-actions", e.search_actions,
                  "actions searched per episode where no library's action succeeds (feasibility)").range(0, 1e5);
  evaluate.option("--planner-noise", e.planner_noise, "sigma of the planner-like actions (normalised units)")
      .range(0, 2);
  evaluate.seed(e.seed, "seed of the held-out episodes");
  evaluate.option("--workers", e.workers, "worker processes").range(1, 64);
  evaluate.out(e.out, "writes PRIMITIVE_DISTRIBUTION.episodes.csv and .json here");
  evaluate.quiet(e.quiet);
  evaluate.action([&] { return stap::apps::data_evaluate(e); });

  stap::apps::DataEvaluationReportOptions r;
  stap::cli::Command& report =
      program.subcommand("evaluation-report", "DIR/skills.md: a table of the stap_data evaluate results in DIR");
  report.option("DIR", r.directory, "a directory of stap_data evaluate results").required().existing_directory();
  report.option("--command", r.command, "the command the table names as its source").value_name("TEXT");
  report.action([&] {
    if (r.command.empty()) r.command = "stap_data evaluation-report " + r.directory;
    return stap::apps::data_evaluation_report(r);
  });
  return program.run(argc, argv);
}
