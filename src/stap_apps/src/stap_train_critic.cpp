// `stap_train critic PRIMITIVE --data DIR`: the dataset pipeline's 8-head critic (nn::DatasetCriticTrainer) on
// every shard of the primitive, within a wall-clock budget, resumable; the curves PNG is redrawn at every
// evaluation and the figures are copied to the library directory beside the skill model the actor will write.

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "stap_cli/cli.hpp"
#include "learning_curves.hpp"
#include "progress_bar.hpp"
#include "stap_nn/dataset_critic.hpp"
#include "stap_nn/file_io.hpp"
#include "stap_train_commands.hpp"

namespace stap::apps {
namespace {

namespace fs = std::filesystem;

constexpr const char* kAbout = R"(Trains the dataset critic of PRIMITIVE (8 Q-heads (96 + 4) -> 256 -> 256 -> 1, MSE on the labels) on the
shards DIR/PRIMITIVE/shard_*.{safetensors,json}, validating on the scenes a hash of the scene seed holds out
(20 %). Re-running the same command resumes the run from its last checkpoint.)";

struct Options {
  std::string primitive, data, out, models = "models/dataset";
  bool no_install = false, quiet = false;
  long max_samples = 0;
  nn::DatasetCriticConfig config;
};

int run(Options o) {
  const std::string& primitive = o.primitive;
  const std::string& data = o.data;
  const std::string out = o.out.empty() ? "out/dataset/" + primitive + "/critic" : o.out;
  const std::string& models = o.models;
  const bool install = !o.no_install, quiet = o.quiet;
  const long max_samples = o.max_samples;
  nn::DatasetCriticConfig& config = o.config;
  config.checkpoint_every = config.eval_every;
  const nn::SkillDataset dataset = nn::load_skill_dataset(data, primitive, false, max_samples);
  std::fprintf(stderr, "critic %s: %lld samples (%lld successes) from %zu shards\n", primitive.c_str(),
               static_cast<long long>(dataset.size()), static_cast<long long>(dataset.successes()),
               dataset.shards.size());
  ProgressBar bar;
  nn::CriticTrainerOptions options;
  options.output_directory = out;
  options.after_evaluation = [&](const std::vector<nn::CriticEvaluationRecord>& h) {
    write_critic_curves(out + "/critic_curves.png", "dataset critic: " + primitive, h);
  };
  if (!quiet) {
    options.on_progress = [&](const nn::CriticTrainingProgress& p) {
      char status[160];
      std::snprintf(status, sizeof(status), "loss %.4f | val AUROC %.3f ECE %.3f @%lld", p.train_loss,
                    p.last ? p.last->validation_auroc : 0.0, p.last ? p.last->validation_ece : 0.0,
                    static_cast<long long>(p.last ? p.last->step : 0));
      bar.update("critic " + primitive, p.step, p.planned_steps > 0 ? p.planned_steps : p.step, p.steps_per_second,
                 status);
    };
  }
  nn::DatasetCriticTrainer trainer(config, dataset, options);
  if (trainer.resume()) std::fprintf(stderr, "resuming %s at step %lld\n", out.c_str(), static_cast<long long>(trainer.step()));
  trainer.train();
  if (!quiet) bar.finish();
  const nn::ModelManifest m = nn::read_manifest(trainer.model_stem());
  const auto& v = m.metrics.at("validation");
  if (install) {
    const fs::path dir = fs::path(models) / primitive;
    fs::create_directories(dir);
    for (const char* f : {"critic.csv", "critic_curves.png"}) {
      nn::write_file_atomically((dir / f).string(), nn::read_file(out + "/" + f));
    }
  }
  std::printf("critic %s: %lld steps (%s); best validation at step %lld: loss %.4f, AUROC %.4f, ECE %.4f, "
              "Brier %.4f; model %s.*\n",
              primitive.c_str(), static_cast<long long>(trainer.step()), trainer.stop_reason().c_str(),
              static_cast<long long>(nn::json_int(v.at("step"))), nn::json_double(v.at("validation_loss")),
              nn::json_double(v.at("validation_auroc")), nn::json_double(v.at("validation_ece")),
              nn::json_double(v.at("validation_brier")), trainer.model_stem().c_str());
  return 0;
}

}  // namespace

void add_critic_command(cli::Command& program) {
  auto o = std::make_shared<Options>();
  nn::DatasetCriticConfig& config = o->config;
  cli::Command& c =
      program.subcommand("critic", "train a primitive's 8-head critic from dataset shards (resumable)");
  c.option("PRIMITIVE", o->primitive, "pick, place, pull or push").required();
  c.option("--data", o->data, "the dataset directory").required().value_name("DIR");
  c.out(o->out, "run directory: checkpoint, critic.csv, critic_curves.png, critic.{safetensors,json} (empty: "
                "out/dataset/PRIMITIVE/critic)");
  c.option("--models", o->models, "copy critic.csv and critic_curves.png to DIR/PRIMITIVE/").value_name("DIR");
  c.flag("--no-install", o->no_install, "do not copy them");
  c.option("--time-budget", config.time_budget_s, "wall-clock budget in seconds (0: steps and epochs decide)")
      .range(0, 1e9)
      .value_name("S");
  c.option("--steps", config.max_steps, "step cap (0: none)").range(0, 1e12);
  c.option("--epochs", config.max_epochs, "epoch cap").range(1e-6, 1e9);
  c.option("--batch", config.batch_size, "batch size").range(1, 1 << 20);
  c.option("--eval-every", config.eval_every, "validate every N steps").range(1, 1e12);
  c.option("--patience", config.patience, "evaluations without improvement before stopping (0: never)")
      .range(0, 1e9);
  c.option("--max-samples", o->max_samples, "read only the first N samples of the shards (0: all)").range(0, 1e12);
  c.option("--seed", config.seed, "seed").range(0, 9.2e18);
  c.threads(config.num_threads, "threads");
  c.quiet(o->quiet);
  c.footer(kAbout);
  c.action([o] { return run(*o); });
}

}  // namespace stap::apps
