#include "stap_nn/skill_library.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include "stap_core/errors.hpp"
#include "stap_nn/dynamics_model.hpp"
#include "stap_nn/ensemble.hpp"
#include "stap_nn/scod_cache.hpp"
#include "stap_nn/thread_pool.hpp"
#include "stap_nn/skill_model.hpp"

namespace stap::nn {

namespace {

MlpArchitecture mlp(int in, int out) {
  MlpArchitecture a;
  a.input_size = in;
  a.hidden_sizes = {256, 256};
  a.output_size = out;
  return a;
}

ModelExpectations expectations(const std::string& kind, const std::string& skill, const SkillLibraryOptions& o) {
  SkillEnvironmentInfo info;
  info.skill = skill;
  info.state_layout = o.state_layout;
  info.normalization = o.normalization;
  info.simulator_preset = o.simulator_preset.value_or("");
  return skill_expectations(kind, info);
}

}  // namespace

const std::vector<SkillSignature>& table_skill_signatures() {
  static const std::vector<SkillSignature> signatures{{"pick", {"object", "support"}, 2},
                                                      {"place", {"object", "target"}, 2},
                                                      {"pull", {"target", "hook"}, 2},
                                                      {"push", {"target", "hook", "rack"}, 2}};
  return signatures;
}

const std::vector<std::string>& library_uncertainty_names() {
  static const std::vector<std::string> names{"none", "ensemble", "critic_heads", "scod"};
  return names;
}

std::string library_uncertainty_name(LibraryUncertainty uncertainty) {
  return library_uncertainty_names().at(static_cast<std::size_t>(uncertainty));
}

LibraryUncertainty parse_library_uncertainty(const std::string& name) {
  const auto& names = library_uncertainty_names();
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) {
    std::string known;
    for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
    throw InvalidArgumentError("unknown uncertainty model '" + name + "' (known: " + known + ")");
  }
  return static_cast<LibraryUncertainty>(it - names.begin());
}

std::unique_ptr<SkillLibrary> SkillLibrary::load(const std::string& directory, const SkillLibraryOptions& options) {
  auto library = std::unique_ptr<SkillLibrary>(new SkillLibrary());
  library->directory_ = directory;
  library->options_ = options;
  std::unique_ptr<ThreadPool> scod_pool;  // made when the first skill's factors need fitting
  for (const std::string& name : options.skills) {
    const auto& table = table_skill_signatures();
    const auto sig = std::find_if(table.begin(), table.end(), [&](const SkillSignature& s) { return s.name == name; });
    if (sig == table.end()) throw NotFoundError("skill library: no signature for skill '" + name + "'");
    auto s = std::make_unique<LibrarySkill>();
    s->signature = *sig;
    const std::string base = directory + "/" + name + "/";
    ModelExpectations sac = expectations("sac_skill", name, options);
    sac.networks = {{"actor", mlp(kStateDimension, 2 * kActionDimension)},
                    {"critic.0", mlp(kStateDimension + kActionDimension, 1)},
                    {"critic.1", mlp(kStateDimension + kActionDimension, 1)}};
    s->sac = load_model(base + "sac", sac);
    ModelExpectations dyn = expectations(kDynamicsKind, name, options);
    dyn.networks = {{kDynamicsNetwork, dynamics_architecture({256, 256})}};
    s->dynamics = load_model(base + "dynamics", dyn);
    s->rollout.name = name;
    // Every Q-head the file has, in order (two from SAC, eight from the dataset pipeline).
    for (int h = 0; s->sac.manifest.find_network("critic." + std::to_string(h)) != nullptr; ++h) {
      s->rollout.critics.push_back(&s->sac.network("critic." + std::to_string(h)));
    }
    s->rollout.dynamics = &s->dynamics.network(kDynamicsNetwork);
    s->rollout.actor = &s->sac.network("actor");
    // A dataset-pipeline skill (more than SAC's two heads) without an ensemble file uses its own heads' spread
    // where an ensemble is asked for, so that the planners' ensemble filter works on either library unchanged.
    const bool heads_for_ensemble = options.uncertainty == LibraryUncertainty::kEnsemble &&
                                    s->rollout.critics.size() > 2 && !std::filesystem::exists(base + "ensemble.json");
    if (options.uncertainty == LibraryUncertainty::kEnsemble && !heads_for_ensemble) {
      s->ensemble = load_model(base + "ensemble", expectations(kEnsembleKind, name, options));
      std::vector<const MlpF*> members;
      for (const auto& [member, net] : s->ensemble->networks) members.push_back(&net);
      s->uncertainty = std::make_unique<QEnsemble>(members);
      s->rollout.uncertainty = s->uncertainty.get();
    } else if (options.uncertainty == LibraryUncertainty::kCriticHeads || heads_for_ensemble) {
      if (s->rollout.critics.size() < 2) {
        throw ModelMismatchError("model " + base + "sac has " + std::to_string(s->rollout.critics.size()) +
                                 " Q-head; the heads' spread needs at least two");
      }
      s->uncertainty = std::make_unique<QEnsemble>(s->rollout.critics);
      s->rollout.uncertainty = s->uncertainty.get();
    } else if (options.uncertainty == LibraryUncertainty::kScod) {
      if (!scod_pool) scod_pool = std::make_unique<ThreadPool>(std::max(1, options.scod_threads));
      const std::string cache = options.scod_cache.empty() ? default_scod_cache_directory() : options.scod_cache;
      ScodCacheEntry entry =
          load_or_fit_scod(name, s->rollout.critics, base + kScodCalibrationFile, options.scod, cache, scod_pool.get());
      s->scod_cache_file = entry.file;
      s->scod_regenerated = entry.regenerated;
      s->uncertainty = std::make_unique<ScodCritic>(s->rollout.critics, std::move(entry.factors), options.scod.prior_scale);
      s->rollout.uncertainty = s->uncertainty.get();
    }
    library->skills_.push_back(std::move(s));
  }
  return library;
}

std::vector<std::string> SkillLibrary::names() const {
  std::vector<std::string> out;
  for (const auto& s : skills_) out.push_back(s->signature.name);
  return out;
}

const LibrarySkill& SkillLibrary::skill(const std::string& name) const {
  for (const auto& s : skills_) {
    if (s->signature.name == name) return *s;
  }
  std::string known;
  for (const auto& s : skills_) known += (known.empty() ? "" : ", ") + s->signature.name;
  throw NotFoundError("unknown skill '" + name + "' (library: " + known + ")");
}

std::string SkillLibrary::revision() const {
  std::set<std::string> revisions;
  for (const auto& s : skills_) {
    revisions.insert(s->sac.manifest.git_revision);
    revisions.insert(s->dynamics.manifest.git_revision);
  }
  std::string out;
  for (const std::string& r : revisions) out += (out.empty() ? "" : ", ") + r;
  return out;
}

ActionVector policy_action(const LibrarySkill& skill, const StateVector& policy_state) {
  const MatrixF out = skill.rollout.actor->predict(policy_state);
  ActionVector a;
  for (int i = 0; i < kActionDimension; ++i) a(i) = std::clamp(std::tanh(out(0, i)), -1.0f, 1.0f);
  return a;
}

void save_ensemble_model(const std::string& stem, const std::vector<MlpF>& members, const SkillEnvironmentInfo& info,
                         const Json& training) {
  ModelManifest m = skill_manifest(kEnsembleKind, info);
  m.settings["aggregation"] = "mean of clamp(Q_m, 0, 1); std of the raw Q_m";
  m.training = training;
  std::vector<std::pair<std::string, const MlpF*>> networks;
  for (std::size_t i = 0; i < members.size(); ++i) networks.push_back({"member." + std::to_string(i), &members[i]});
  save_model(stem, m, networks);
}

}  // namespace stap::nn
