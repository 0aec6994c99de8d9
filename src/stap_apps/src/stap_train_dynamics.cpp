// `stap_train dynamics NAME`: trains one skill's dynamics model on the successful transitions of its saved SAC
// replay buffer (reference §5.2) and installs it as <models>/<skill>/dynamics.{safetensors,json}, with the
// held-out figures (per-feature error, position error median and p90) in the manifest. Resumable: the run
// directory holds an atomic checkpoint and the CSV logs.

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "cli.hpp"
#include "progress_bar.hpp"
#include "stap_nn/dynamics_trainer.hpp"
#include "stap_train_commands.hpp"

namespace stap::apps {
namespace {

namespace fs = std::filesystem;

const char* kUsage = R"(usage: stap_train dynamics NAME [options]

Trains the dynamics model of skill NAME (a residual MLP (96 + 4) -> 256 -> 256 -> 96) on the successful
transitions of the skill's replay buffer. Re-running the same command resumes from the last checkpoint.

options:
  --replay FILE   the SAC replay buffer (default out/train/NAME/replay.safetensors)
  --out DIR       run directory (default out/train/NAME/dynamics)
  --models DIR    install into DIR/NAME/dynamics.* (default models); --no-install skips it
  --steps N       gradient steps (default 750000, the reference)
  --batch N       batch size (default 128: the reference's 512 over four skills)
  --seed N        seed          --threads N   threads (results do not depend on it)
  --quiet         no progress display
)";

int run(const std::vector<std::string>& args) {
  if (args.empty() || args[0].empty() || args[0][0] == '-') throw UsageError("the skill NAME comes first");
  const std::string skill = args[0];
  std::string replay = "out/train/" + skill + "/replay.safetensors", out = "out/train/" + skill + "/dynamics";
  std::string models = "models";
  bool install = true, quiet = false;
  nn::DynamicsConfig config;
  for (std::size_t i = 1; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--replay") replay = option_value(args, i);
    else if (a == "--out") out = option_value(args, i);
    else if (a == "--models") models = option_value(args, i);
    else if (a == "--no-install") install = false;
    else if (a == "--quiet") quiet = true;
    else if (a == "--steps") config.training.train_steps = parse_count(a, option_value(args, i));
    else if (a == "--batch") config.training.batch_size = static_cast<int>(parse_count(a, option_value(args, i)));
    else if (a == "--seed") config.training.seed = parse_count(a, option_value(args, i));
    else if (a == "--threads") config.training.num_threads = static_cast<int>(parse_count(a, option_value(args, i)));
    else throw UsageError("unknown option '" + a + "'");
  }
  nn::Json description;
  const nn::ReplayBuffer buffer = nn::ReplayBuffer::load(replay, &description);
  const SkillEnvironmentInfo environment = nn::environment_from_description(description);
  if (environment.skill != skill) {
    throw UsageError(replay + " is the replay buffer of '" + environment.skill + "', not '" + skill + "'");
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

int dynamics_command(const std::vector<std::string>& args) {
  return run_guarded("stap_train dynamics", kUsage, args, [&] { return run(args); });
}

}  // namespace stap::apps
