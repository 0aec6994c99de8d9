// `stap_train uncertainty NAME --method ensemble|scod`: the uncertainty model of one skill's Q (reference §5.3).
//   ensemble: trains M critics on the skill's replay buffer and installs <models>/<skill>/ensemble.*;
//   scod:     draws the skill's SCOD calibration subset <models>/<skill>/scod_calibration.safetensors when it
//             is missing (or --redraw), then builds the factor cache through nn::SkillLibrary (kScod), as a
//             planner's first use would: the factors are never in models/, they regenerate deterministically
//             from the critics, the subset and the config (the cache key; a matching cache is reused).
// Afterwards (or alone, --evaluate-only), the OOD figure: how well the model's Q std at the policy's
// deterministic action — the std the planner gets from nn::SkillLibrary with kEnsemble or kScod — separates
// held-out scenes of the training distribution from scenes of the skill's OOD task file
// (config/tasks/ood/ood_<skill>.yaml: tipped boxes, stacked boxes, objects in the OOD zone); for the ensemble
// recorded as metrics.ood of <models>/<skill>/ensemble.json, for SCOD printed (recording it in a file of
// models/ would change nothing the cache depends on, but the subset's file is part of the key).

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
#include "stap_nn/scod_cache.hpp"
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

// Seed streams of the OOD figure (derive_seed(seed, stream, j)), disjoint from the SAC trainer's (1, 2) and
// its test's (5, 6).
constexpr std::uint64_t kHeldOutStream = 7;
constexpr std::uint64_t kOodStream = 8;
// The SCOD calibration subset's scenes (9) and action noise (10).
constexpr std::uint64_t kCalibrationStream = 9;
constexpr std::uint64_t kCalibrationNoiseStream = 10;
constexpr double kCalibrationActionSigma = 0.3;  // the policy CEM's initial σ: the actions the planner asks about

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
  // nn::auroc takes scores in [0, 1]; s / (1 + s) keeps their order (all an AUROC sees) for SCOD's std > 1.
  for (double& x : scores) x = x / (1.0 + x);
  return nn::auroc(scores, labels);
}

/// Measures the OOD figure of the installed <models>/<skill>/ensemble.* and writes it into the manifest's
/// metrics (the weights are unchanged): ood_auroc, in_distribution_std_median, ood_std_median,
/// in_distribution_episodes, ood_episodes, and the details (per OOD variant, task files, seeds) in
/// ood_evaluation.
// The skill's training environment (DIR/NAME/config.yaml when present) on train_<skill>.
sim::SkillEnvironmentConfig training_environment(const std::string& models, const std::string& skill) {
  SkillTrainingConfig training;
  const fs::path config_file = fs::path(models) / skill / "config.yaml";
  if (fs::is_regular_file(config_file)) training = config::load_config_file<SkillTrainingConfig>(config_file.string());
  sim::SkillEnvironmentConfig environment = training.environment;
  environment.skill = skill;
  environment.task.clear();  // train_<skill>
  return environment;
}

// The library of one skill, checked against `manifest`'s layout, with `uncertainty`.
std::unique_ptr<nn::SkillLibrary> load_skill(const std::string& models, const std::string& skill,
                                             const nn::ModelManifest& manifest, nn::LibraryUncertainty uncertainty,
                                             const std::string& scod_cache) {
  nn::SkillLibraryOptions options;
  options.skills = {skill};
  options.state_layout = manifest.state_layout;
  options.normalization = manifest.normalization;
  options.simulator_preset = manifest.simulator_preset;
  options.uncertainty = uncertainty;
  options.scod_cache = scod_cache;
  return nn::SkillLibrary::load(models, options);
}

void evaluate_ood(const std::string& models, const std::string& skill, const OodOptions& o, bool quiet,
                  nn::LibraryUncertainty uncertainty = nn::LibraryUncertainty::kEnsemble,
                  const std::string& scod_cache = "") {
  // Printed, not recorded: SCOD, and a dataset skill's Q-heads where it has no ensemble file (what the library
  // gives for kEnsemble then).
  const bool heads = uncertainty == nn::LibraryUncertainty::kEnsemble &&
                     !fs::exists(fs::path(models) / skill / "ensemble.json");
  const bool scod = uncertainty == nn::LibraryUncertainty::kScod;
  const bool printed_only = scod || heads;
  const std::string stem = (fs::path(models) / skill / (printed_only ? "sac" : "ensemble")).string();
  nn::ModelManifest manifest = nn::read_manifest(stem);
  const sim::SkillEnvironmentConfig held_out = training_environment(models, skill);
  sim::SkillEnvironmentConfig ood = held_out;
  ood.task = o.task.empty() ? (sim::resolve_tasks_dir(held_out.tasks_dir) / "ood" / ("ood_" + skill + ".yaml")).string()
                            : o.task;
  ood.scene.tipping_probability = 1.0;
  const sim::TaskSpec ood_task = sim::load_task(ood.task, ood.tasks_dir);

  const auto library = load_skill(models, skill, manifest, uncertainty, scod_cache);

  const auto start = std::chrono::steady_clock::now();
  ProgressBar bar;
  const SceneStds in = ensemble_stds(library->skill(skill), held_out, o, kHeldOutStream, quiet ? nullptr : &bar);
  const SceneStds out = ensemble_stds(library->skill(skill), ood, o, kOodStream, quiet ? nullptr : &bar);
  if (!quiet) bar.finish();
  const double auroc = ood_auroc(in.std, out.std);

  nn::Json details = nn::Json::object();
  details["score"] = scod ? "SCOD std of the minimum Q-head at the deterministic policy action (ScodCritic)"
                     : heads ? "population std of the Q-heads' raw Q at the deterministic policy action (QEnsemble)"
                          : "population std of the members' raw Q at the deterministic policy action (QEnsemble)";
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
  if (printed_only) {
    std::printf("%s %s: OOD AUROC %.3f (Q std median: held-out %.4f over %zu scenes, OOD %.4f over %zu scenes)%s\n",
                scod ? "scod" : "Q-heads", skill.c_str(), auroc, median(in.std), in.std.size(), median(out.std),
                out.std.size(), per_variant.c_str());
    return;
  }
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
  std::string skill, method, replay, out, models = "models", cache;
  bool quiet = false, evaluate_only = false, no_ood = false, redraw = false;
  long samples = 0;  // 0: the method's default
  std::int64_t seed = 0;
  cli::Option seed_option;  // --seed: applied to both methods only when given
  OodOptions ood;
  nn::EnsembleConfig ensemble;
};

// Draws the calibration subset: the policy state of scenes reset(derive_seed(seed, 9, j)) of train_<skill>
// and the deterministic policy action plus N(0, 0.3²) noise (clamped), the actions the planners evaluate.
nn::MatrixF draw_calibration(const std::string& models, const std::string& skill, const nn::LibrarySkill& s,
                             long rows, std::uint64_t seed, int* skipped) {
  sim::SimulatedSkillEnvironment environment(training_environment(models, skill));
  nn::MatrixF inputs(rows, kStateDimension + kActionDimension);
  nn::Rng noise(nn::derive_seed(seed, kCalibrationNoiseStream, 0));
  Eigen::Index filled = 0;
  *skipped = 0;
  for (std::uint64_t j = 0; filled < rows; ++j) {
    SkillObservation obs;
    try {
      obs = environment.reset(nn::derive_seed(seed, kCalibrationStream, j));
    } catch (const sim::SceneGenerationError&) {
      if (++*skipped > 10 * rows) throw std::runtime_error("scod: too many seeds without a scene for " + skill);
      continue;
    }
    ActionVector a = nn::policy_action(s, obs.policy_state);
    for (int i = 0; i < kActionDimension; ++i) {
      a(i) = std::clamp(a(i) + static_cast<float>(kCalibrationActionSigma * nn::standard_normal(noise)), -1.0f, 1.0f);
    }
    inputs.row(filled).head<kStateDimension>() = obs.policy_state;
    inputs.row(filled).tail<kActionDimension>() = a;
    ++filled;
  }
  return inputs;
}

int build_scod(const Options& o, const OodOptions& ood) {
  const std::string calibration = (fs::path(o.models) / o.skill / nn::kScodCalibrationFile).string();
  const nn::ModelManifest manifest = nn::read_manifest((fs::path(o.models) / o.skill / "sac").string());
  if (o.redraw || !fs::exists(calibration)) {
    const long rows = o.samples > 0 ? o.samples : 2048;
    const auto plain = load_skill(o.models, o.skill, manifest, nn::LibraryUncertainty::kNone, "");
    int skipped = 0;
    const nn::MatrixF inputs =
        draw_calibration(o.models, o.skill, plain->skill(o.skill), rows, static_cast<std::uint64_t>(o.seed), &skipped);
    nn::save_scod_calibration(
        calibration, inputs,
        {{"skill", o.skill},
         {"drawn_by", "stap_train uncertainty " + o.skill + " --method scod --samples " + std::to_string(rows) +
                          " --seed " + std::to_string(o.seed)},
         {"scenes", "train_" + o.skill + ", reset(derive_seed(" + std::to_string(o.seed) + ", " +
                        std::to_string(kCalibrationStream) + ", j)), " + std::to_string(skipped) + " seeds without a scene"},
         {"actions", "deterministic policy action + N(0, 0.3^2), clamped to [-1, 1]"},
         {"sac_weights_fnv1a64", manifest.weights_fnv1a64}});
    std::printf("scod %s: calibration subset of %ld rows written to %s\n", o.skill.c_str(), rows, calibration.c_str());
  }
  const auto start = std::chrono::steady_clock::now();
  const auto library = load_skill(o.models, o.skill, manifest, nn::LibraryUncertainty::kScod, o.cache);
  const nn::LibrarySkill& s = library->skill(o.skill);
  const auto& factors = static_cast<const nn::ScodCritic&>(*s.uncertainty).factors();
  std::printf("scod %s: %zu heads' factors %s %s in %.1f s (K = %ld, top eigenvalue of head 0 %.3g)\n",
              o.skill.c_str(), factors.size(), s.scod_regenerated ? "fitted into" : "read from",
              s.scod_cache_file.c_str(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
              static_cast<long>(factors.at(0).basis.cols()), factors.at(0).eigenvalues(0));
  if (ood.enabled) evaluate_ood(o.models, o.skill, ood, o.quiet, nn::LibraryUncertainty::kScod, o.cache);
  return 0;
}

int run(Options o) {
  const std::string skill = o.skill;
  const std::string method = o.method;
  const std::string replay = o.replay.empty() ? "out/train/" + skill + "/replay.safetensors" : o.replay;
  const std::string out = o.out.empty() ? "out/train/" + skill + "/ensemble" : o.out;
  const std::string& models = o.models;
  const bool quiet = o.quiet, evaluate_only = o.evaluate_only;
  const long samples = o.samples;
  OodOptions ood = o.ood;
  ood.enabled = !o.no_ood;
  nn::EnsembleConfig ensemble = o.ensemble;
  if (o.seed_option.given()) ensemble.training.seed = o.seed;  // scod: the calibration subset's seed (o.seed)
  ood.seed = static_cast<std::uint64_t>(ensemble.training.seed);
  const nn::LibraryUncertainty kind = method == "scod" ? nn::LibraryUncertainty::kScod : nn::LibraryUncertainty::kEnsemble;
  if (evaluate_only) {
    if (!ood.enabled) throw cli::UsageError("--evaluate-only with --no-ood has nothing to do");
    evaluate_ood(models, skill, ood, quiet, kind, o.cache);
    return 0;
  }
  if (method == "scod") return build_scod(o, ood);
  nn::Json description;
  const nn::ReplayBuffer buffer = nn::ReplayBuffer::load(replay, &description);
  const SkillEnvironmentInfo environment = nn::environment_from_description(description);
  ProgressBar bar;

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

  throw cli::UsageError("unknown --method " + method);
}

}  // namespace

void add_uncertainty_command(cli::Command& program) {
  auto o = std::make_shared<Options>();
  cli::Command& c = program.subcommand("uncertainty", "train a skill's critic ensemble or fit its SCOD factors");
  c.option("NAME", o->skill, "the skill: pick, place, pull or push").required();
  c.option("--method", o->method,
           "ensemble: train a critic ensemble; scod: draw the calibration subset (when missing) and build the "
           "SCOD factor cache")
      .required()
      .choices({"ensemble", "scod"});
  c.option("--replay", o->replay, "the SAC replay buffer (empty: out/train/NAME/replay.safetensors)")
      .value_name("FILE");
  c.out(o->out, "run directory of the ensemble (empty: out/train/NAME/ensemble)");
  c.option("--models", o->models,
           "skill library: scod reads DIR/NAME/sac.* and writes DIR/NAME/scod_calibration.safetensors, ensemble "
           "installs DIR/NAME/ensemble.*")
      .value_name("DIR");
  c.option("--cache", o->cache,
           "SCOD factor cache (empty: $STAP_SCOD_CACHE, $XDG_CACHE_HOME/stap/scod or ~/.cache/stap/scod)")
      .value_name("DIR");
  c.flag("--redraw", o->redraw, "scod: draw the calibration subset again even when DIR/NAME has one");
  c.option("--members", o->ensemble.members, "ensemble size").range(2, 64);
  c.option("--steps", o->ensemble.training.train_steps, "gradient steps per member").range(0, 1e12);
  c.option("--samples", o->samples,
           "ensemble: transitions drawn from the buffer (0: 100000); scod: rows of a new calibration subset (0: 2048)")
      .range(0, 1e12);
  o->seed = o->ensemble.training.seed;
  o->seed_option = c.option("--seed", o->seed, "seed of the ensemble, or of a new SCOD calibration subset").range(0, 9.2e18);
  c.threads(o->ensemble.training.num_threads, "threads");
  c.quiet(o->quiet);
  c.flag("--evaluate-only", o->evaluate_only,
         "only measure the OOD figure: of DIR/NAME/ensemble.* (added to its manifest), or of SCOD (printed)");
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
