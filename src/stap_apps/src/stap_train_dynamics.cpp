// `stap_train dynamics NAME`: trains one skill's dynamics model on the successful transitions of its saved SAC
// replay buffer (reference §5.2) and installs it as <models>/<skill>/dynamics.{safetensors,json}, with the
// held-out figures (per-feature error, position error median and p90) in the manifest. Resumable: the run
// directory holds an atomic checkpoint and the CSV logs.

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "stap_cli/cli.hpp"
#include "progress_bar.hpp"
#include "stap_nn/dynamics_trainer.hpp"
#include "stap_nn/skill_dataset.hpp"
#include "stap_train_commands.hpp"

namespace stap::apps {
namespace {

namespace fs = std::filesystem;

constexpr const char* kAbout = R"(Trains the dynamics model of skill NAME (a residual MLP (96 + 4) -> 256 -> 256 -> 96) on the successful
transitions of the skill's replay buffer (or of dataset shards, --data). Re-running the same command resumes
from the last checkpoint.)";

struct Options {
  std::string skill, replay, data, out, models;
  bool no_install = false, quiet = false;
  nn::DynamicsConfig config;
};

std::pair<nn::ReplayBuffer, SkillEnvironmentInfo> load_replay(const std::string& path) {
  nn::Json description;
  nn::ReplayBuffer buffer = nn::ReplayBuffer::load(path, &description);
  return {std::move(buffer), nn::environment_from_description(description)};
}

std::pair<nn::ReplayBuffer, SkillEnvironmentInfo> load_dataset_successes(const std::string& data,
                                                                         const std::string& skill) {
  const nn::SkillDataset dataset = nn::load_skill_dataset(data, skill, true);
  std::fprintf(stderr, "dynamics %s: %lld successful of %lld transitions from %zu shards\n", skill.c_str(),
               static_cast<long long>(dataset.successes()), static_cast<long long>(dataset.size()),
               dataset.shards.size());
  return {nn::successful_transitions(dataset), dataset.environment};
}

int run(const Options& o) {
  const std::string& skill = o.skill;
  const std::string& data = o.data;
  const std::string replay = o.replay.empty() ? "out/train/" + skill + "/replay.safetensors" : o.replay;
  const std::string out = !o.out.empty() ? o.out : "out/" + std::string(data.empty() ? "train/" : "dataset/") + skill + "/dynamics";
  const std::string models = !o.models.empty() ? o.models : data.empty() ? "models" : "models/dataset";
  const bool install = !o.no_install, quiet = o.quiet;
  const nn::DynamicsConfig& config = o.config;
  const auto [buffer, environment] = data.empty() ? load_replay(replay) : load_dataset_successes(data, skill);
  if (data.empty() && environment.skill != skill) {
    throw cli::UsageError(replay + " is the replay buffer of '" + environment.skill + "', not '" + skill + "'");
  }
  ProgressBar bar;
  nn::DynamicsTrainingOptions options;
  options.output_directory = out;
  if (!quiet) {
    options.on_progress = [&](const nn::RegressionProgress& p) {
      bar.update("dynamics " + skill, p.step, p.total_steps, p.steps_per_second,
                 "loss " + std::to_string(p.loss), p.step == p.total_steps);
    };
  }
  const nn::DynamicsMetrics m = nn::train_dynamics(config, buffer, environment, options);
  if (!quiet) bar.finish();
  if (install) {
    const fs::path target = fs::path(models) / skill;
    fs::create_directories(target);
    for (const char* ext : {".safetensors", ".json"}) {
      fs::copy_file(fs::path(out) / (std::string("dynamics") + ext), target / (std::string("dynamics") + ext),
                    fs::copy_options::overwrite_existing);
    }
  }
  std::printf("dynamics %s: %lld held-out transitions, position error median %.2f mm (p90 %.2f mm), moved rows "
              "%.2f mm%s\n",
              skill.c_str(), static_cast<long long>(m.transitions), 1e3 * m.position_error_median_m,
              1e3 * m.position_error_p90_m, 1e3 * m.moved_position_error_median_m,
              install ? ("; installed in " + (fs::path(models) / skill).string()).c_str() : "");
  return 0;
}

}  // namespace

void add_dynamics_command(cli::Command& program) {
  auto o = std::make_shared<Options>();
  cli::Command& c =
      program.subcommand("dynamics", "train a skill's dynamics model from its replay buffer (resumable)");
  c.option("NAME", o->skill, "the skill: pick, place, pull or push").required();
  c.option("--replay", o->replay, "the SAC replay buffer (empty: out/train/NAME/replay.safetensors)")
      .value_name("FILE");
  c.option("--data", o->data, "instead: the successful transitions of the dataset shards DIR/NAME/shard_*")
      .value_name("DIR");
  c.out(o->out, "run directory (empty: out/train/NAME/dynamics, with --data out/dataset/NAME/dynamics)");
  c.option("--models", o->models, "install into DIR/NAME/dynamics.* (empty: models, with --data models/dataset)")
      .value_name("DIR");
  c.flag("--no-install", o->no_install, "do not install the model");
  c.option("--steps", o->config.training.train_steps, "gradient steps (the reference: 750000)").range(0, 1e12);
  c.option("--batch", o->config.training.batch_size, "batch size (the reference's 512 over four skills)")
      .range(1, 1 << 20);
  c.option("--seed", o->config.training.seed, "seed").range(0, 9.2e18);
  c.threads(o->config.training.num_threads, "threads (results do not depend on it)");
  c.quiet(o->quiet);
  c.footer(kAbout);
  c.action([o] { return run(*o); });
}

}  // namespace stap::apps
