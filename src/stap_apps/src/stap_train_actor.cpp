// `stap_train actor PRIMITIVE --data DIR`: the dataset pipeline's actor (nn::DatasetActorTrainer) against the
// frozen critic `stap_train critic` wrote, resumable; installs the skill model (actor + the critic's heads) as
// <models>/<primitive>/sac.*, which nn::SkillLibrary loads like the SAC pipeline's.

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "stap_cli/cli.hpp"
#include "learning_curves.hpp"
#include "progress_bar.hpp"
#include "stap_nn/dataset_actor.hpp"
#include "stap_nn/dataset_critic.hpp"
#include "stap_nn/file_io.hpp"
#include "stap_train_commands.hpp"

namespace stap::apps {
namespace {

namespace fs = std::filesystem;

constexpr const char* kAbout = R"(Trains the dataset actor of PRIMITIVE (tanh-Gaussian 96 -> 256 -> 256 -> 8) against the frozen dataset critic
(min over its heads), with a learned temperature towards entropy -4, on the states of the shards
DIR/PRIMITIVE/shard_*. Re-running the same command resumes the run from its last checkpoint.)";

struct Options {
  std::string primitive, data, critic, out, models = "models/dataset";
  bool no_install = false, quiet = false;
  long max_samples = 0;
  nn::DatasetActorConfig config;
};

int run(Options o) {
  const std::string& primitive = o.primitive;
  const std::string& data = o.data;
  const std::string critic = o.critic.empty() ? "out/dataset/" + primitive + "/critic/critic" : o.critic;
  const std::string out = o.out.empty() ? "out/dataset/" + primitive + "/actor" : o.out;
  const std::string& models = o.models;
  const bool install = !o.no_install, quiet = o.quiet;
  const long max_samples = o.max_samples;
  nn::DatasetActorConfig& config = o.config;
  if (config.time_budget_s <= 0 && config.max_steps == 0) throw cli::UsageError("without --time-budget, give --steps");
  config.checkpoint_every = config.eval_every;
  const nn::SkillDataset dataset = nn::load_skill_dataset(data, primitive, false, max_samples);
  const std::vector<nn::MlpF> heads = nn::load_dataset_critic(critic, dataset.environment);
  std::fprintf(stderr, "actor %s: %lld samples from %zu shards, critic %s (%zu heads)\n", primitive.c_str(),
               static_cast<long long>(dataset.size()), dataset.shards.size(), critic.c_str(), heads.size());
  ProgressBar bar;
  nn::ActorTrainerOptions options;
  options.output_directory = out;
  options.training_notes["critic_model"] = critic;
  options.after_evaluation = [&](const std::vector<nn::ActorEvaluationRecord>& h) {
    write_actor_curves(out + "/actor_curves.png", "dataset actor: " + primitive, h, config.target_entropy);
  };
  if (!quiet) {
    options.on_progress = [&](std::int64_t step, std::int64_t planned, double rate) {
      bar.update("actor " + primitive, step, planned > 0 ? planned : step, rate, planned > 0 ? "" : "timing the steps");
    };
  }
  nn::DatasetActorTrainer trainer(config, dataset, heads, options);
  if (trainer.resume()) std::fprintf(stderr, "resuming %s at step %lld\n", out.c_str(), static_cast<long long>(trainer.step()));
  trainer.train();
  if (!quiet) bar.finish();
  const auto& last = trainer.history().back();
  if (install) {
    const fs::path dir = fs::path(models) / primitive;
    fs::create_directories(dir);
    for (const char* f : {"sac.safetensors", "sac.json", "actor.csv", "actor_curves.png"}) {
      nn::write_file_atomically((dir / f).string(), nn::read_file(out + "/" + f));
    }
  }
  std::printf("actor %s: %lld steps; validation min Q at tanh(mu) %.4f, entropy %.2f, temperature %.4g; model %s.*%s\n",
              primitive.c_str(), static_cast<long long>(trainer.step()), last.validation_q, last.entropy,
              last.temperature, trainer.model_stem().c_str(),
              install ? ("; installed in " + (fs::path(models) / primitive).string()).c_str() : "");
  return 0;
}

}  // namespace

void add_actor_command(cli::Command& program) {
  auto o = std::make_shared<Options>();
  nn::DatasetActorConfig& config = o->config;
  cli::Command& c =
      program.subcommand("actor", "train a primitive's actor against its frozen dataset critic (resumable)");
  c.option("PRIMITIVE", o->primitive, "pick, place, pull or push").required();
  c.option("--data", o->data, "the dataset directory").required().value_name("DIR");
  c.option("--critic", o->critic, "the critic model (empty: out/dataset/PRIMITIVE/critic/critic)").value_name("STEM");
  c.out(o->out, "run directory (empty: out/dataset/PRIMITIVE/actor)");
  c.option("--models", o->models, "install DIR/PRIMITIVE/sac.{safetensors,json}, actor.csv, actor_curves.png")
      .value_name("DIR");
  c.flag("--no-install", o->no_install, "do not install the model");
  c.option("--time-budget", config.time_budget_s, "wall-clock budget in seconds (0: --steps decides)")
      .range(0, 1e9)
      .value_name("S");
  c.option("--steps", config.max_steps, "step cap (the reference's; 0: none, then a budget is needed)")
      .range(0, 1e12);
  c.option("--batch", config.batch_size, "batch size").range(1, 1 << 20);
  c.option("--eval-every", config.eval_every, "evaluate every N steps").range(1, 1e12);
  c.option("--max-samples", o->max_samples, "read only the first N samples of the shards (0: all)").range(0, 1e12);
  c.option("--seed", config.seed, "seed").range(0, 9.2e18);
  c.threads(config.num_threads, "threads");
  c.quiet(o->quiet);
  c.footer(kAbout);
  c.action([o] { return run(*o); });
}

}  // namespace stap::apps
