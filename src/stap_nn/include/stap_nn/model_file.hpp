#pragma once

/// @file
/// Model files: `<stem>.safetensors` holds the weights, `<stem>.json` the manifest that says what they mean.
///
/// Tensors follow PyTorch's nn.Linear and the names the project's PyTorch tools use
/// (shared/bench/torch_rollout.py): network `<name>` with Linear layers l = 0, 1, … stores
/// `<name>.<l>.weight` [out, in] and `<name>.<l>.bias` [out], float32 little-endian. A SAC skill model has
/// networks "actor", "critic.0", "critic.1"; a dynamics model "dynamics". (torch_rollout.py's rollout files
/// add the skeleton step in front: critic.<t>.<h>.<l>; an exporter renames.)
///
/// The manifest (JSON) records: format and version, kind and skill, every network's architecture, the state
/// layout and the normalisation table, the simulator preset, kind-specific settings, the training config and
/// seed, the git revision, metrics, and the weights file with its FNV-1a checksum. Loading compares it with
/// what the running code expects and refuses (ModelMismatchError) with every difference spelled out.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "stap_core/errors.hpp"
#include "stap_core/normalization.hpp"
#include "stap_nn/json_values.hpp"
#include "stap_nn/mlp.hpp"

namespace stap::nn {

/// A model file that does not fit the running code (layout, normalisation, preset, architecture, …).
class ModelMismatchError : public FailedPreconditionError {
 public:
  using FailedPreconditionError::FailedPreconditionError;
};

struct NamedArchitecture {
  std::string name;
  MlpArchitecture architecture;
};

Json to_json(const MlpArchitecture& architecture);
/// @throws Json::exception (nlohmann) for missing or malformed fields.
MlpArchitecture architecture_from_json(const Json& json);
Json to_json(const NormalizationTable& table);
NormalizationTable normalization_from_json(const Json& json);
/// "head", "paper_era" or "custom", plus "+reference_empty_rows" when empty rows are normalised like real ones.
std::string normalization_name(const NormalizationTable& table);
/// Same ranges (bit for bit) and the same empty-row rule.
bool same_normalization(const NormalizationTable& a, const NormalizationTable& b);

struct ModelManifest {
  static constexpr const char* kFormat = "stap.model";
  static constexpr int kFormatVersion = 1;

  std::string kind;   ///< "sac_skill", "dynamics", …
  std::string skill;  ///< "pick", …
  std::vector<NamedArchitecture> networks;
  std::string state_layout;
  NormalizationTable normalization = NormalizationTable::head();
  std::string simulator_preset;
  Json settings = Json::object();  ///< kind-specific settings, e.g. the actor's log σ range
  Json training = Json::object();  ///< training config, seed, steps
  std::string git_revision;
  Json metrics = Json::object();
  std::string weights_file;     ///< file name of the weights, in the manifest's directory (set by save_model)
  std::string weights_fnv1a64;  ///< checksum of the weights file; empty: not checked (hand-made files)

  Json to_json() const;
  /// @throws FileFormatError naming `source` and the bad field.
  static ModelManifest from_json(const Json& json, const std::string& source);
  const NamedArchitecture* find_network(const std::string& name) const;
};

/// What the running code needs from a model; unset optionals are not checked.
struct ModelExpectations {
  std::optional<std::string> kind;
  std::optional<std::string> skill;
  std::optional<std::string> state_layout;
  std::optional<NormalizationTable> normalization;
  std::optional<std::string> simulator_preset;
  std::vector<NamedArchitecture> networks;  ///< each must be in the file with exactly this architecture
};

/// One sentence per difference, e.g. "state layout: the file has 'a', this build expects 'b'".
std::vector<std::string> manifest_differences(const ModelManifest& manifest, const ModelExpectations& expected);

struct ModelPaths {
  std::string weights;   ///< <stem>.safetensors
  std::string manifest;  ///< <stem>.json
};
ModelPaths model_paths(const std::string& stem);

/// Writes the weights of `networks` (names as in manifest.networks, which is filled from them) and then the
/// manifest, each atomically. Fills weights_file, weights_fnv1a64 and (when empty) git_revision.
/// @throws FileFormatError if a file cannot be written; stap::InvalidArgumentError for duplicate names.
void save_model(const std::string& stem, ModelManifest manifest,
                const std::vector<std::pair<std::string, const MlpF*>>& networks);

struct LoadedModel {
  ModelManifest manifest;
  std::vector<std::pair<std::string, MlpF>> networks;
  /// @throws stap::NotFoundError.
  const MlpF& network(const std::string& name) const;
};

/// Reads the manifest, checks it against `expected`, then reads and checks the weights (checksum, every
/// network's tensors with the manifest's shapes).
/// @throws ModelMismatchError listing every difference; FileFormatError for missing or malformed files.
LoadedModel load_model(const std::string& stem, const ModelExpectations& expected);

/// The manifest alone. @throws FileFormatError.
ModelManifest read_manifest(const std::string& stem);

}  // namespace stap::nn
