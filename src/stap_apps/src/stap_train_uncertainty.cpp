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
#include <memory>
#include <string>
#include <vector>

#include "stap_cli/cli.hpp"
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

constexpr const char* kAbout = R"(The environment is the skill's (DIR/NAME/config.yaml when present); held-out scenes use seeds of a stream
that training and testing never use (the SAC trainer: derive_seed(seed, 1 | 2, j), its test: 5 | 6).)";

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

struct Options {
  std::string skill, method, replay, out, models = "models", cache = default_cache();
  bool quiet = false, evaluate_only = false, no_ood = false;
  long samples = 0;  // 0: the method's default
  std::int64_t seed = 0;
  cli::Option seed_option;  // --seed: applied to both methods only when given
  OodOptions ood;
  nn::EnsembleConfig ensemble;
  nn::ScodConfig scod;
};

int run(Options o) {
  const std::string skill = o.skill;
  const std::string method = o.method;
  const std::string replay = o.replay.empty() ? "out/train/" + skill + "/replay.safetensors" : o.replay;
  const std::string out = o.out.empty() ? "out/train/" + skill + "/ensemble" : o.out;
  const std::string& models = o.models;
  const std::string& cache = o.cache;
  const bool quiet = o.quiet, evaluate_only = o.evaluate_only;
  const long samples = o.samples;
  OodOptions ood = o.ood;
  ood.enabled = !o.no_ood;
  nn::EnsembleConfig ensemble = o.ensemble;
  nn::ScodConfig scod = o.scod;
  if (o.seed_option.given()) ensemble.training.seed = scod.seed = o.seed;
  if (method == "scod" && evaluate_only) {
    throw cli::UsageError("--evaluate-only measures an ensemble (--method ensemble)");
  }
  ood.seed = static_cast<std::uint64_t>(ensemble.training.seed);
  if (evaluate_only) {
    if (!ood.enabled) throw cli::UsageError("--evaluate-only with --no-ood has nothing to do");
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

void add_uncertainty_command(cli::Command& program) {
  auto o = std::make_shared<Options>();
  cli::Command& c = program.subcommand("uncertainty", "train a skill's critic ensemble or fit its SCOD factors");
  c.option("NAME", o->skill, "the skill: pick, place, pull or push").required();
  c.option("--method", o->method, "ensemble: train a critic ensemble; scod: fit the SCOD factor cache")
      .required()
      .choices({"ensemble", "scod"});
  c.option("--replay", o->replay, "the SAC replay buffer (empty: out/train/NAME/replay.safetensors)")
      .value_name("FILE");
  c.out(o->out, "run directory of the ensemble (empty: out/train/NAME/ensemble)");
  c.option("--models", o->models, "skill library: scod reads DIR/NAME/sac.*, ensemble installs DIR/NAME/ensemble.*")
      .value_name("DIR");
  c.option("--cache", o->cache, "SCOD factor cache ($XDG_CACHE_HOME/stap/scod or ~/.cache/stap/scod)")
      .value_name("DIR");
  c.option("--members", o->ensemble.members, "ensemble size").range(2, 64);
  c.option("--steps", o->ensemble.training.train_steps, "gradient steps per member").range(0, 1e12);
  c.option("--samples", o->samples, "transitions drawn from the buffer (0: ensemble 100000, scod 10000)")
      .range(0, 1e12);
  o->seed = o->ensemble.training.seed;
  o->seed_option = c.option("--seed", o->seed, "seed (of the ensemble and of SCOD)").range(0, 9.2e18);
  c.threads(o->ensemble.training.num_threads, "threads");
  c.quiet(o->quiet);
  c.flag("--evaluate-only", o->evaluate_only,
         "only measure the installed DIR/NAME/ensemble.* on OOD scenes and add the figure to its manifest");
  c.option("--ood-task", o->ood.task,
           "OOD scenes, drawn with every tippable box tipped (empty: ood/ood_NAME.yaml in the tasks directory)")
      .value_name("FILE");
  c.option("--ood-episodes", o->ood.episodes, "scenes of each kind: held-out training scenes and OOD scenes")
      .range(1, 1e7);
  c.flag("--no-ood", o->no_ood, "skip the OOD figure");
  c.footer(kAbout);
  c.action([o] { return run(*o); });
}

}  // namespace stap::apps
