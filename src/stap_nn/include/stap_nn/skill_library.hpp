#pragma once

/// @file
/// A skill library directory as the servers and planners use it: per skill `<dir>/<skill>/sac.*` (actor and
/// its Q-heads critic.0 … critic.<K−1>: the SAC pipeline's twin critics, or the dataset pipeline's 8 heads),
/// `<dir>/<skill>/dynamics.*`, optionally `<dir>/<skill>/ensemble.*` (critic ensemble) and
/// `<dir>/<skill>/scod_calibration.safetensors` (the subset SCOD's factors are fitted from, scod_cache.hpp),
/// each checked against what this build expects (ModelMismatchError naming every difference), plus the
/// table domain's skill signatures (argument types and counts).

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "stap_core/environment.hpp"
#include "stap_nn/model_file.hpp"
#include "stap_nn/rollout.hpp"
#include "stap_nn/scod.hpp"

namespace stap::nn {

/// A skill's object arguments, e.g. push(target: box, hook: hook[, rack: rack]).
struct SkillSignature {
  std::string name;
  std::vector<std::string> argument_types;  ///< in argument order
  int min_arguments = 0;                    ///< the trailing ones beyond this are optional
};

/// pick(object, support), place(object, target), pull(target, hook), push(target, hook[, rack]).
const std::vector<SkillSignature>& table_skill_signatures();

/// The std of Q the planners' uncertainty filter and LCB use (names: none, ensemble, critic_heads, scod).
/// kEnsemble: the separate critic ensemble (`ensemble.*`), or, for a skill model with more than two Q-heads
/// (the dataset pipeline's 8) and no ensemble file, kCriticHeads; kCriticHeads: the spread of the skill
/// model's own Q-heads (at least two) as the std, the mean of their clipped values as the mean (QEnsemble);
/// kScod: SCOD on the skill's Q-heads (ScodCritic), its factors fitted from `scod_calibration.safetensors` on
/// first use and cached (scod_cache.hpp).
enum class LibraryUncertainty { kNone, kEnsemble, kCriticHeads, kScod };

/// "none", "ensemble", "critic_heads", "scod", in the enum's order.
const std::vector<std::string>& library_uncertainty_names();
std::string library_uncertainty_name(LibraryUncertainty uncertainty);
/// @throws stap::InvalidArgumentError naming the known names.
LibraryUncertainty parse_library_uncertainty(const std::string& name);

struct SkillLibraryOptions {
  std::vector<std::string> skills{"pick", "place", "pull", "push"};
  /// What every model must match; the preset is checked only when set.
  std::string state_layout = kStateLayoutId;
  NormalizationTable normalization = NormalizationTable::head();
  std::optional<std::string> simulator_preset;
  LibraryUncertainty uncertainty = LibraryUncertainty::kNone;
  /// kScod: the factor cache directory (empty: default_scod_cache_directory()), the fit's settings and the
  /// threads that fit missing factors (the result does not depend on them).
  std::string scod_cache;
  ScodConfig scod;
  int scod_threads = 2;
};

struct LibrarySkill {
  SkillSignature signature;
  LoadedModel sac;
  LoadedModel dynamics;
  std::optional<LoadedModel> ensemble;
  std::unique_ptr<QUncertainty> uncertainty;
  std::string scod_cache_file;  ///< kScod: where the factors are cached
  bool scod_regenerated = false;  ///< kScod: the factors were fitted by this load (no cache had them)
  RolloutSkill rollout;  ///< points into the models above
};

class SkillLibrary {
 public:
  /// @throws ModelMismatchError (every difference, per file); FileFormatError for missing or damaged
  ///         files; stap::NotFoundError for a skill without a signature.
  static std::unique_ptr<SkillLibrary> load(const std::string& directory, const SkillLibraryOptions& options = {});

  const std::string& directory() const { return directory_; }
  const SkillLibraryOptions& options() const { return options_; }
  std::vector<std::string> names() const;
  /// @throws stap::NotFoundError naming the known skills.
  const LibrarySkill& skill(const std::string& name) const;
  /// The models' git revisions, distinct, joined by ", ".
  std::string revision() const;

 private:
  std::string directory_;
  SkillLibraryOptions options_;
  std::vector<std::unique_ptr<LibrarySkill>> skills_;
};

/// The deterministic policy action clamp(tanh(μ(Γ(s))), −1, 1) for one policy state (allocates; one call).
ActionVector policy_action(const LibrarySkill& skill, const StateVector& policy_state);

/// Critic ensemble files: `<stem>.*` with networks member.<m>.
void save_ensemble_model(const std::string& stem, const std::vector<MlpF>& members, const SkillEnvironmentInfo& info,
                         const Json& training);

}  // namespace stap::nn
