#pragma once

/// @file
/// Dataset shards: one file pair per (primitive, shard index) of labelled primitive executions, as the
/// dataset generator (stap_data) writes them and the dataset trainers read them (issue 13).
///
///   <stem>.safetensors  tensors state [N, 96] F32, next_state [N, 96] F32 (dynamics order, normalised),
///                       action [N, 4] F32, reward [N] F32 (0/1), num_object_rows [N] U8,
///                       num_argument_rows [N] U8, call [N] I32, scene_seed [N] I64, failure [N] U8;
///                       metadata format "stap.dataset_shard", version, primitive, shard_index.
///   <stem>.json         the manifest: format, version, every DatasetShardInfo field, the sample and success
///                       counts, per call its count and successes, failure counts by name, the git revision,
///                       and the tensor file's name, size and FNV-1a 64 checksum.
///
/// Both are written atomically (temporary + rename), the manifest last and after removing an old one: a
/// shard exists exactly when its manifest does, and a manifest always describes the tensor file beside it.
///
/// Notes on the API as briefed:
/// - call and scene_seed are stored as I32 / I64: the safetensors code (and numpy's loaders of the format)
///   have no U32 / U64 dtypes here; the values are bit-identical reinterpretations (uint32 ↔ int32,
///   uint64 ↔ int64).
/// - Errors are stap::nn::FileFormatError (file_io.hpp; stap_core has none), the message naming the file.
/// - Added read_dataset_shard_info() (the manifest alone, for tools that need the info without the tensors).

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "stap_core/environment.hpp"
#include "stap_nn/replay_buffer.hpp"

namespace stap::nn {

constexpr int kDatasetShardVersion = 1;
inline constexpr const char* kDatasetShardFormat = "stap.dataset_shard";

struct DatasetSample {
  /// States in dynamics order, normalised; action in [−1, 1]⁴; reward 0/1; the row counts.
  Transition transition;
  std::uint32_t call = 0;        ///< index into DatasetShardInfo::calls
  std::uint64_t scene_seed = 0;  ///< the seed the scene was sampled from (train/validation splits hash it)
  std::uint8_t failure = 0;      ///< index into DatasetShardInfo::failure_reasons; 0 ("none") ⇔ reward 1
};
bool operator==(const DatasetSample& a, const DatasetSample& b);

struct DatasetShardInfo {
  std::string primitive;  ///< "pick" | "place" | "pull" | "push" (equals environment.skill)
  std::uint32_t shard_index = 0;
  std::uint64_t seed = 0;            ///< the generator's seed for this shard
  SkillEnvironmentInfo environment;  ///< layout, normalisation, simulator preset
  std::vector<std::string> symbolic_states;        ///< e.g. "on(red_box, table) inhand(hook)"
  std::vector<std::string> calls;                  ///< e.g. "pick(red_box, table)"
  std::vector<std::uint32_t> call_symbolic_state;  ///< per call: index into symbolic_states
  std::vector<std::string> failure_reasons;        ///< names, [0] == "none"
  nlohmann::ordered_json generator = nlohmann::ordered_json::object();  ///< the generator's config
};

struct DatasetShard {
  DatasetShardInfo info;
  std::vector<DatasetSample> samples;
};

/// <data_dir>/<primitive>/shard_<index, at least 5 digits>.
std::string dataset_shard_stem(const std::string& data_dir, const std::string& primitive, std::uint32_t index);

/// Writes <stem>.safetensors then <stem>.json (see the file comment); the directory must exist. Same inputs
/// give identical bytes (within one build: the manifest records its git revision).
/// @throws stap::InvalidArgumentError for inconsistent input (primitive ≠ environment.skill, failure
///         reasons not starting with "none", a call, failure or symbolic-state index out of range, reward
///         not 0/1 or not matching failure == 0, bad row counts); FileFormatError if a file cannot be written.
void write_dataset_shard(const std::string& stem, const DatasetShardInfo& info,
                         const std::vector<DatasetSample>& samples);

/// Reads and checks a shard. @throws FileFormatError naming the file and the cause: missing, not a shard,
/// other primitive, other format version, tensor sizes inconsistent, checksum mismatch or truncation,
/// indices or labels out of range.
DatasetShard read_dataset_shard(const std::string& stem, const std::string& expected_primitive);

/// The manifest's info alone (no tensors read). @throws as read_dataset_shard for the manifest's causes.
DatasetShardInfo read_dataset_shard_info(const std::string& stem, const std::string& expected_primitive);

/// The manifest is present, parses, is of this format and version, and the tensor file beside it has the
/// recorded size (the checksum is left to read_dataset_shard). Never throws.
bool dataset_shard_complete(const std::string& stem);

/// The stems of the shards (manifests) in <data_dir>/<primitive>, sorted by index.
/// @throws FileFormatError naming the directory if data_dir or its primitive subdirectory does not exist.
std::vector<std::string> list_dataset_shards(const std::string& data_dir, const std::string& primitive);

}  // namespace stap::nn
