// `stap_train uncertainty NAME --method ensemble|scod`: the uncertainty model of one skill's Q (reference §5.3).
//   ensemble: trains M critics on the skill's replay buffer and installs <models>/<skill>/ensemble.*;
//   scod:     fits the SCOD factors of the installed critics (<models>/<skill>/sac.*) and writes them to the
//             cache (--cache), never into models/: they are regenerated deterministically from the same
//             critics, replay buffer and config (the cache key), and skipped when the cache already matches.
// After installing an ensemble (or alone, --evaluate-only), the OOD figure: how well the ensemble's Q std at the
// policy's deterministic action — the std the planner gets from nn::SkillLibrary with kEnsemble — separates
// held-out scenes of the training distribution from scenes of the skill's OOD task file
// (config/tasks/ood/ood_<skill>.yaml: tipped boxes, stacked boxes, objects in the OOD zone), recorded as
// metrics.ood of <models>/<skill>/ensemble.json.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "cli.hpp"
#include "progress_bar.hpp"
#include "skill_training_config.hpp"
#include "stap_nn/dynamics_trainer.hpp"
#include "stap_nn/ensemble.hpp"
#include "stap_nn/file_io.hpp"
#include "stap_nn/json_config.hpp"
#include "stap_nn/model_file.hpp"
#include "stap_nn/random.hpp"
#include "stap_nn/scod.hpp"
#include "stap_nn/skill_library.hpp"
#include "stap_nn/skill_evaluation.hpp"
#include "stap_nn/skill_model.hpp"
#include "stap_sim/skill_environment.hpp"
#include "stap_sim/task_spec.hpp"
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

the OOD figure of an ensemble (after installing it; with --evaluate-only instead of training):
  --evaluate-only     only measure the installed DIR/NAME/ensemble.* and add the figure to its manifest
  --ood-task FILE     OOD scenes, drawn with every tippable box tipped (default: ood/ood_NAME.yaml in the
                      tasks directory)
  --ood-episodes N    scenes of each kind: held-out training scenes and OOD scenes (default 1000)
  --no-ood            skip the figure
The environment is the skill's (DIR/NAME/config.yaml when present); held-out scenes use seeds of a stream
that training and testing never use (the SAC trainer: derive_seed(seed, 1 | 2, j), its test: 5 | 6).
)";

std::string default_cache() {
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return std::string(x) + "/stap/scod";
  if (const char* h = std::getenv("HOME"); h && *h) return std::string(h) + "/.cache/stap/scod";
  return ".cache/stap/scod";
}

// Seed streams of the OOD figure (derive_seed(seed, stream, j)), disjoint from the SAC trainer's (1, 2) and
// its test's (5, 6).
constexpr std::uint64_t kHeldOutStream = 7;
constexpr std::uint64_t kOodStream = 8;

struct OodOptions {
  bool enabled = true;
  std::string task;  // "" : ood/ood_<skill>.yaml in the tasks directory
  int episodes = 1000;
  std::uint64_t seed = 0;
};

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  const std::size_t n = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(n), v.end());
  const double upper = v[n];
  if (v.size() % 2) return upper;
  return 0.5 * (upper + *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(n)));
}

/// The ensemble's Q std at the deterministic policy action of the scenes reset(derive_seed(seed, stream, j)),
/// j < episodes, and the task variant each scene was drawn from; seeds without a scene are skipped.
struct SceneStds {
  std::vector<double> std;
  std::vector<int> variant;
  int skipped = 0;
};

SceneStds ensemble_stds(const nn::LibrarySkill& skill, const sim::SkillEnvironmentConfig& config,
                        const OodOptions& o, std::uint64_t stream, ProgressBar* bar) {
  sim::SimulatedSkillEnvironment environment(config);
  nn::MatrixF inputs(o.episodes, kStateDimension + kActionDimension);
  SceneStds out;
  const auto start = std::chrono::steady_clock::now();
  for (int j = 0; j < o.episodes; ++j) {
    try {
      const SkillObservation obs = environment.reset(nn::derive_seed(o.seed, stream, static_cast<std::uint64_t>(j)));
      const auto row = static_cast<Eigen::Index>(out.variant.size());
      inputs.row(row).head<kStateDimension>() = obs.policy_state;
      inputs.row(row).tail<kActionDimension>() = nn::policy_action(skill, obs.policy_state);
      out.variant.push_back(environment.scene().variant);
    } catch (const sim::SceneGenerationError&) {
      ++out.skipped;
    }
    if (bar) {
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      bar->update(stream == kOodStream ? "OOD scenes" : "held-out scenes", j + 1, o.episodes,
                  seconds > 0 ? (j + 1) / seconds : 0, std::to_string(out.skipped) + " seeds without a scene",
                  j + 1 == o.episodes);
    }
  }
  const auto rows = static_cast<Eigen::Index>(out.variant.size());
  std::vector<float> mean(out.variant.size()), std(out.variant.size());
  if (rows > 0) {
    skill.uncertainty->reserve(rows, 1);
    skill.uncertainty->evaluate(inputs.topRows(rows), mean.data(), std.data(), 0);
  }
  out.std.assign(std.begin(), std.end());
  return out;
}

/// AUROC of the std as a detector of OOD scenes (held-out: negative, OOD: positive).
double ood_auroc(const std::vector<double>& held_out, const std::vector<double>& ood) {
  std::vector<double> scores = held_out, labels(held_out.size(), 0.0);
  scores.insert(scores.end(), ood.begin(), ood.end());
  labels.resize(scores.size(), 1.0);
  return nn::auroc(scores, labels);
}

/// Measures the OOD figure of the installed <models>/<skill>/ensemble.* and writes it into the manifest's
/// metrics (the weights are unchanged): ood_auroc, in_distribution_std_median, ood_std_median,
/// in_distribution_episodes, ood_episodes, and the details (per OOD variant, task files, seeds) in
/// ood_evaluation.
void evaluate_ood(const std::string& models, const std::string& skill, const OodOptions& o, bool quiet) {
  const std::string stem = (fs::path(models) / skill / "ensemble").string();
  nn::ModelManifest manifest = nn::read_manifest(stem);
  SkillTrainingConfig training;
  const fs::path config_file = fs::path(models) / skill / "config.yaml";
  if (fs::is_regular_file(config_file)) training = config::load_config_file<SkillTrainingConfig>(config_file.string());
  sim::SkillEnvironmentConfig held_out = training.environment;
  held_out.skill = skill;
  held_out.task.clear();  // train_<skill>
  sim::SkillEnvironmentConfig ood = held_out;
  ood.task = o.task.empty() ? (sim::resolve_tasks_dir(held_out.tasks_dir) / "ood" / ("ood_" + skill + ".yaml")).string()
                            : o.task;
  ood.scene.tipping_probability = 1.0;
  const sim::TaskSpec ood_task = sim::load_task(ood.task, ood.tasks_dir);

  nn::SkillLibraryOptions options;
  options.skills = {skill};
  options.state_layout = manifest.state_layout;
  options.normalization = manifest.normalization;
  options.simulator_preset = manifest.simulator_preset;
  options.uncertainty = nn::LibraryUncertainty::kEnsemble;
  const auto library = nn::SkillLibrary::load(models, options);

  const auto start = std::chrono::steady_clock::now();
  ProgressBar bar;
  const SceneStds in = ensemble_stds(library->skill(skill), held_out, o, kHeldOutStream, quiet ? nullptr : &bar);
  const SceneStds out = ensemble_stds(library->skill(skill), ood, o, kOodStream, quiet ? nullptr : &bar);
  if (!quiet) bar.finish();
  const double auroc = ood_auroc(in.std, out.std);

  nn::Json details = nn::Json::object();
  details["score"] = "population std of the members' raw Q at the deterministic policy action (QEnsemble)";
  details["in_distribution_task"] = "train_" + skill;
  details["ood_task"] = ood_task.name;
  details["ood_tipping_probability"] = ood.scene.tipping_probability;
  details["seeds"] = "derive_seed(" + std::to_string(o.seed) + ", " + std::to_string(kHeldOutStream) +
                     " (held-out) | " + std::to_string(kOodStream) + " (OOD), j), j < " + std::to_string(o.episodes);
  details["seeds_without_scene"] = in.skipped + out.skipped;
  nn::Json variants = nn::Json::array();
  std::string per_variant;
  for (std::size_t v = 0; v < ood_task.variants.size(); ++v) {
    std::vector<double> stds;
    for (std::size_t i = 0; i < out.std.size(); ++i) {
      if (out.variant[i] == static_cast<int>(v)) stds.push_back(out.std[i]);
    }
    const double std_median = median(stds), variant_auroc = ood_auroc(in.std, stds);
    nn::Json j = nn::Json::object();
    j["description"] = ood_task.variants[v].description;
    j["episodes"] = static_cast<long>(stds.size());
    j["std_median"] = std_median;
    j["auroc"] = variant_auroc;
    char line[64];
    std::snprintf(line, sizeof line, ": %zu scenes, std median %.4f, AUROC %.3f", stds.size(), std_median, variant_auroc);
    per_variant += "\n  " + ood_task.variants[v].description + line;
    variants.push_back(j);
  }
  details["variants"] = variants;
  details["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  manifest.metrics["ood_auroc"] = auroc;
  manifest.metrics["in_distribution_std_median"] = median(in.std);
  manifest.metrics["ood_std_median"] = median(out.std);
  manifest.metrics["in_distribution_episodes"] = static_cast<long>(in.std.size());
  manifest.metrics["ood_episodes"] = static_cast<long>(out.std.size());
  manifest.metrics["ood_evaluation"] = details;
  nn::write_file_atomically(nn::model_paths(stem).manifest, manifest.to_json().dump(2) + "\n");
  std::printf("ensemble %s: OOD AUROC %.3f (Q std median: held-out %.4f over %zu scenes, OOD %.4f over %zu scenes)%s\n"
              "recorded in %s\n",
              skill.c_str(), auroc, median(in.std), in.std.size(), median(out.std), out.std.size(),
              per_variant.c_str(), nn::model_paths(stem).manifest.c_str());
}

int run(const std::vector<std::string>& args) {
  if (args.empty() || args[0].empty() || args[0][0] == '-') throw UsageError("the skill NAME comes first");
  const std::string skill = args[0];
  std::string method, replay = "out/train/" + skill + "/replay.safetensors", out = "out/train/" + skill + "/ensemble";
  std::string models = "models", cache = default_cache();
  bool quiet = false, evaluate_only = false;
  long samples = -1;
  OodOptions ood;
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
    else if (a == "--evaluate-only") evaluate_only = true;
    else if (a == "--ood-task") ood.task = option_value(args, i);
    else if (a == "--ood-episodes") ood.episodes = static_cast<int>(parse_count(a, option_value(args, i)));
    else if (a == "--no-ood") ood.enabled = false;
    else if (a == "--members") ensemble.members = static_cast<int>(parse_count(a, option_value(args, i)));
    else if (a == "--steps") ensemble.training.train_steps = parse_count(a, option_value(args, i));
    else if (a == "--samples") samples = parse_count(a, option_value(args, i));
    else if (a == "--seed") ensemble.training.seed = scod.seed = parse_count(a, option_value(args, i));
    else if (a == "--threads") ensemble.training.num_threads = static_cast<int>(parse_count(a, option_value(args, i)));
    else throw UsageError("unknown option '" + a + "'");
  }
  if (method != "ensemble" && method != "scod") throw UsageError("--method must be ensemble or scod");
  if (method == "scod" && evaluate_only) throw UsageError("--evaluate-only measures an ensemble (--method ensemble)");
  if (ood.episodes < 1) throw UsageError("--ood-episodes must be at least 1");
  ood.seed = static_cast<std::uint64_t>(ensemble.training.seed);
  if (evaluate_only) {
    if (!ood.enabled) throw UsageError("--evaluate-only with --no-ood has nothing to do");
    evaluate_ood(models, skill, ood, quiet);
    return 0;
  }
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
    if (ood.enabled) evaluate_ood(models, skill, ood, quiet);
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
