// `stap_train uncertainty NAME --method ensemble|scod`: the uncertainty model of one skill's Q (reference §5.3).
//   ensemble: trains M critics on the skill's replay buffer and installs <models>/<skill>/ensemble.*;
//   scod:     fits the SCOD factors of the installed critics (<models>/<skill>/sac.*) and writes them to the
//             cache (--cache), never into models/: they are regenerated deterministically from the same
//             critics, replay buffer and config (the cache key), and skipped when the cache already matches.

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "cli.hpp"
#include "progress_bar.hpp"
#include "stap_nn/dynamics_trainer.hpp"
#include "stap_nn/ensemble.hpp"
#include "stap_nn/json_archive.hpp"
#include "stap_nn/scod.hpp"
#include "stap_nn/skill_library.hpp"
#include "stap_nn/skill_model.hpp"
#include "stap_train_commands.hpp"

namespace stap::apps {
namespace {

namespace fs = std::filesystem;

const char* kUsage = R"(usage: stap_train uncertainty NAME --method ensemble|scod [options]

options:
  --replay FILE   the SAC replay buffer (default out/train/NAME/replay.safetensors)
  --out DIR       run directory of the ensemble (default out/train/NAME/ensemble)
  --models DIR    skill library (default models): scod reads DIR/NAME/sac.*, ensemble installs DIR/NAME/ensemble.*
  --cache DIR     SCOD factor cache (default $XDG_CACHE_HOME/stap/scod or ~/.cache/stap/scod)
  --members N     ensemble size (default 4)        --steps N    gradient steps per member (default 20000)
  --samples N     transitions drawn from the buffer (ensemble 100000, scod 10000)
  --seed N        seed                             --threads N  threads
  --quiet         no progress display
)";

std::string default_cache() {
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return std::string(x) + "/stap/scod";
  if (const char* h = std::getenv("HOME"); h && *h) return std::string(h) + "/.cache/stap/scod";
  return ".cache/stap/scod";
}

int run(const std::vector<std::string>& args) {
  if (args.empty() || args[0].empty() || args[0][0] == '-') throw UsageError("the skill NAME comes first");
  const std::string skill = args[0];
  std::string method, replay = "out/train/" + skill + "/replay.safetensors", out = "out/train/" + skill + "/ensemble";
  std::string models = "models", cache = default_cache();
  bool quiet = false;
  long samples = -1;
  nn::EnsembleConfig ensemble;
  nn::ScodConfig scod;
  for (std::size_t i = 1; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--method") method = option_value(args, i);
    else if (a == "--replay") replay = option_value(args, i);
    else if (a == "--out") out = option_value(args, i);
    else if (a == "--models") models = option_value(args, i);
    else if (a == "--cache") cache = option_value(args, i);
    else if (a == "--quiet") quiet = true;
    else if (a == "--members") ensemble.members = static_cast<int>(parse_count(a, option_value(args, i)));
    else if (a == "--steps") ensemble.training.train_steps = parse_count(a, option_value(args, i));
    else if (a == "--samples") samples = parse_count(a, option_value(args, i));
    else if (a == "--seed") ensemble.training.seed = scod.seed = parse_count(a, option_value(args, i));
    else if (a == "--threads") ensemble.training.num_threads = static_cast<int>(parse_count(a, option_value(args, i)));
    else throw UsageError("unknown option '" + a + "'");
  }
  if (method != "ensemble" && method != "scod") throw UsageError("--method must be ensemble or scod");
  nn::Json description;
  const nn::ReplayBuffer buffer = nn::ReplayBuffer::load(replay, &description);
  const SkillEnvironmentInfo environment = nn::environment_from_description(description);
  ProgressBar bar;
  const int threads = ensemble.training.num_threads;

  if (method == "ensemble") {
    if (samples > 0) ensemble.num_samples = samples;
    const nn::CriticDataset data =
        nn::critic_dataset(buffer, ensemble.num_samples, static_cast<std::uint64_t>(ensemble.training.seed));
    const auto members = nn::train_ensemble(ensemble, data, out, [&](int m, const nn::RegressionProgress& p) {
      if (!quiet) bar.update("member " + std::to_string(m), p.step, p.total_steps, p.steps_per_second,
                             "loss " + std::to_string(p.loss));
    });
    if (!quiet) bar.finish();
    nn::save_ensemble_model((fs::path(models) / skill / "ensemble").string(), members, environment,
                            nn::config_to_json(ensemble));
    std::printf("ensemble %s: %d members installed in %s\n", skill.c_str(), ensemble.members,
                (fs::path(models) / skill).string().c_str());
    return 0;
  }

  if (samples > 0) scod.num_samples = samples;
  const nn::LoadedModel sac =
      nn::load_model((fs::path(models) / skill / "sac").string(), nn::skill_expectations("sac_skill", environment));
  const std::string key = sac.manifest.weights_fnv1a64 + ":" + nn::config_to_json(scod).dump() + ":" +
                          std::to_string(buffer.size());
  const std::string path = (fs::path(cache) / (skill + ".safetensors")).string();
  std::vector<nn::ScodFactors> factors;
  if (nn::load_scod_factors(path, key, factors)) {
    std::printf("scod %s: the cache %s already matches\n", skill.c_str(), path.c_str());
    return 0;
  }
  const nn::CriticDataset data = nn::critic_dataset(buffer, scod.num_samples, static_cast<std::uint64_t>(scod.seed));
  nn::ThreadPool pool(threads);
  for (const char* head : {"critic.0", "critic.1"}) {
    const auto start = std::chrono::steady_clock::now();
    factors.push_back(nn::fit_scod(sac.network(head), data.inputs, scod, &pool, [&](std::int64_t d, std::int64_t t) {
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (!quiet) bar.update(std::string("scod ") + head, d, t, seconds > 0 ? double(d) / seconds : 0, "batches");
    }));
  }
  if (!quiet) bar.finish();
  fs::create_directories(cache);
  nn::save_scod_factors(path, key, factors);
  std::printf("scod %s: factors (K = %d, T = %d, top eigenvalue %.3g / %.3g) cached in %s\n", skill.c_str(),
              scod.num_eigs, scod.sketch_size, factors[0].eigenvalues(0), factors[1].eigenvalues(0), path.c_str());
  return 0;
}

}  // namespace

int uncertainty_command(const std::vector<std::string>& args) {
  return run_guarded("stap_train uncertainty", kUsage, args, [&] { return run(args); });
}

}  // namespace stap::apps
