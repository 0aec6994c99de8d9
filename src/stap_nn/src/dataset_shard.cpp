#include "stap_nn/dataset_shard.hpp"

#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <regex>
#include <utility>

#include "stap_core/errors.hpp"
#include "stap_nn/build_info.hpp"
#include "stap_nn/file_io.hpp"
#include "stap_nn/model_file.hpp"
#include "stap_nn/safetensors.hpp"

namespace stap::nn {

namespace {

namespace fs = std::filesystem;
using OJson = nlohmann::ordered_json;

constexpr std::int64_t S = kStateDimension;
constexpr std::int64_t A = kActionDimension;

// The normalisation table goes through model_file's (de)serialiser so that shards and model files describe
// it identically; that code uses stap_nn's own JSON type, so the value crosses as text.
using TableJson = decltype(to_json(std::declval<const NormalizationTable&>()));

OJson environment_to_json(const SkillEnvironmentInfo& e) {
  OJson j = OJson::object();
  j["skill"] = e.skill;
  j["state_layout"] = e.state_layout;
  j["normalization"] = OJson::parse(to_json(e.normalization).dump());
  j["simulator_preset"] = e.simulator_preset;
  return j;
}

SkillEnvironmentInfo environment_from_json(const OJson& j, const std::string& path) {
  SkillEnvironmentInfo e;
  e.skill = j.at("skill").get<std::string>();
  e.state_layout = j.at("state_layout").get<std::string>();
  try {
    e.normalization = normalization_from_json(TableJson::parse(j.at("normalization").dump()));
  } catch (const nlohmann::json::exception&) {
    throw;
  } catch (const std::exception& x) {
    throw FileFormatError(path + ": environment.normalization: " + x.what());
  }
  e.simulator_preset = j.at("simulator_preset").get<std::string>();
  return e;
}

std::string weights_name(const std::string& stem) { return fs::path(stem).filename().string() + ".safetensors"; }

void check_info(const DatasetShardInfo& info, const std::string& where) {
  auto bad = [&](const std::string& what) { throw InvalidArgumentError(where + ": " + what); };
  if (info.primitive.empty()) bad("the primitive is empty");
  if (info.environment.skill != info.primitive) {
    bad("the environment's skill '" + info.environment.skill + "' is not the primitive '" + info.primitive + "'");
  }
  if (info.failure_reasons.empty() || info.failure_reasons[0] != "none") bad("failure_reasons[0] must be \"none\"");
  if (info.failure_reasons.size() > 256) bad("more than 256 failure reasons (stored as U8)");
  if (info.call_symbolic_state.size() != info.calls.size()) {
    bad(std::to_string(info.calls.size()) + " calls but " + std::to_string(info.call_symbolic_state.size()) +
        " call_symbolic_state entries");
  }
  for (std::size_t c = 0; c < info.call_symbolic_state.size(); ++c) {
    if (info.call_symbolic_state[c] >= info.symbolic_states.size()) {
      bad("call " + std::to_string(c) + " names symbolic state " + std::to_string(info.call_symbolic_state[c]) +
          " of " + std::to_string(info.symbolic_states.size()));
    }
  }
  if (!info.generator.is_object()) bad("the generator config must be a JSON object");
}

// "" when the sample is consistent with `info`, else what is wrong.
std::string sample_problem(const DatasetSample& s, const DatasetShardInfo& info) {
  const Transition& t = s.transition;
  if (s.call >= info.calls.size()) return "call " + std::to_string(s.call) + " of " + std::to_string(info.calls.size());
  if (s.failure >= info.failure_reasons.size()) {
    return "failure " + std::to_string(s.failure) + " of " + std::to_string(info.failure_reasons.size());
  }
  if (t.reward != 0.0f && t.reward != 1.0f) return "reward " + std::to_string(t.reward) + " is not 0 or 1";
  if ((t.reward == 1.0f) != (s.failure == 0)) return "reward and failure disagree (failure 0 means success)";
  if (t.num_object_rows < 0 || t.num_object_rows >= kMaxObjects || t.num_argument_rows < 0 ||
      t.num_argument_rows > t.num_object_rows) {
    return "bad row counts (" + std::to_string(t.num_object_rows) + " objects, " +
           std::to_string(t.num_argument_rows) + " arguments)";
  }
  return "";
}

struct Columns {
  std::vector<float> state, next_state, action, reward;
  std::vector<std::uint8_t> objects, arguments, failure;
  std::vector<std::int32_t> call;
  std::vector<std::int64_t> scene_seed;

  void resize(std::size_t n) {
    state.resize(n * S);
    next_state.resize(n * S);
    action.resize(n * A);
    reward.resize(n);
    objects.resize(n);
    arguments.resize(n);
    failure.resize(n);
    call.resize(n);
    scene_seed.resize(n);
  }
  std::vector<TensorView> views() const {
    const auto n = static_cast<std::int64_t>(reward.size());
    return {{"state", DType::kF32, {n, S}, state.data()},
            {"next_state", DType::kF32, {n, S}, next_state.data()},
            {"action", DType::kF32, {n, A}, action.data()},
            {"reward", DType::kF32, {n}, reward.data()},
            {"num_object_rows", DType::kU8, {n}, objects.data()},
            {"num_argument_rows", DType::kU8, {n}, arguments.data()},
            {"call", DType::kI32, {n}, call.data()},
            {"scene_seed", DType::kI64, {n}, scene_seed.data()},
            {"failure", DType::kU8, {n}, failure.data()}};
  }
};

OJson manifest_json(const DatasetShardInfo& info, const std::vector<DatasetSample>& samples,
                    const std::string& weights_file, std::size_t weights_bytes, const std::string& checksum) {
  std::vector<std::int64_t> call_count(info.calls.size(), 0), call_success(info.calls.size(), 0);
  std::vector<std::int64_t> failure_count(info.failure_reasons.size(), 0);
  std::int64_t successes = 0;
  for (const DatasetSample& s : samples) {
    ++call_count[s.call];
    ++failure_count[s.failure];
    if (s.transition.reward == 1.0f) {
      ++successes;
      ++call_success[s.call];
    }
  }
  OJson j = OJson::object();
  j["format"] = kDatasetShardFormat;
  j["version"] = kDatasetShardVersion;
  j["primitive"] = info.primitive;
  j["shard_index"] = info.shard_index;
  j["seed"] = info.seed;
  j["environment"] = environment_to_json(info.environment);
  j["samples"] = samples.size();
  j["successes"] = successes;
  j["symbolic_states"] = info.symbolic_states;
  j["calls"] = info.calls;
  j["call_symbolic_state"] = info.call_symbolic_state;
  j["failure_reasons"] = info.failure_reasons;
  OJson per_call = OJson::array();
  for (std::size_t c = 0; c < info.calls.size(); ++c) {
    per_call.push_back({{"call", info.calls[c]}, {"count", call_count[c]}, {"successes", call_success[c]}});
  }
  j["per_call"] = per_call;
  OJson failures = OJson::object();
  for (std::size_t f = 0; f < info.failure_reasons.size(); ++f) failures[info.failure_reasons[f]] = failure_count[f];
  j["failure_counts"] = failures;
  j["generator"] = info.generator;
  j["git_revision"] = build_git_revision();
  j["tensors"] = {{"file", weights_file}, {"bytes", weights_bytes}, {"fnv1a64", checksum}};
  return j;
}

OJson read_manifest_json(const std::string& path) {
  if (!fs::exists(path)) throw FileFormatError(path + ": missing (no such dataset shard)");
  try {
    return OJson::parse(read_file(path));
  } catch (const nlohmann::json::exception& e) {
    throw FileFormatError(path + ": not a dataset shard manifest: " + e.what());
  }
}

// Checks format, version and primitive, and returns the info.
DatasetShardInfo info_from_manifest(const OJson& j, const std::string& path, const std::string& expected_primitive) {
  try {
    if (!j.is_object() || !j.contains("format") || j.at("format") != kDatasetShardFormat) {
      throw FileFormatError(path + ": not a dataset shard manifest (format is not '" + kDatasetShardFormat + "')");
    }
    const int version = j.at("version").get<int>();
    if (version != kDatasetShardVersion) {
      throw FileFormatError(path + ": dataset shard format version " + std::to_string(version) +
                            ", this build reads version " + std::to_string(kDatasetShardVersion));
    }
    DatasetShardInfo info;
    info.primitive = j.at("primitive").get<std::string>();
    if (!expected_primitive.empty() && info.primitive != expected_primitive) {
      throw FileFormatError(path + ": a shard of primitive '" + info.primitive + "', expected '" +
                            expected_primitive + "'");
    }
    info.shard_index = j.at("shard_index").get<std::uint32_t>();
    info.seed = j.at("seed").get<std::uint64_t>();
    info.environment = environment_from_json(j.at("environment"), path);
    info.symbolic_states = j.at("symbolic_states").get<std::vector<std::string>>();
    info.calls = j.at("calls").get<std::vector<std::string>>();
    info.call_symbolic_state = j.at("call_symbolic_state").get<std::vector<std::uint32_t>>();
    info.failure_reasons = j.at("failure_reasons").get<std::vector<std::string>>();
    info.generator = j.at("generator");
    check_info(info, path);
    return info;
  } catch (const nlohmann::json::exception& e) {
    throw FileFormatError(path + ": malformed dataset shard manifest: " + e.what());
  } catch (const InvalidArgumentError& e) {
    throw FileFormatError(std::string("inconsistent dataset shard manifest: ") + e.what());
  }
}

}  // namespace

bool operator==(const DatasetSample& a, const DatasetSample& b) {
  return a.transition == b.transition && a.call == b.call && a.scene_seed == b.scene_seed && a.failure == b.failure;
}

std::string dataset_shard_stem(const std::string& data_dir, const std::string& primitive, std::uint32_t index) {
  char name[32];
  std::snprintf(name, sizeof(name), "shard_%05" PRIu32, index);
  return (fs::path(data_dir) / primitive / name).string();
}

void write_dataset_shard(const std::string& stem, const DatasetShardInfo& info,
                         const std::vector<DatasetSample>& samples) {
  check_info(info, "dataset shard " + stem);
  Columns c;
  c.resize(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const DatasetSample& s = samples[i];
    if (const std::string p = sample_problem(s, info); !p.empty()) {
      throw InvalidArgumentError("dataset shard " + stem + ": sample " + std::to_string(i) + ": " + p);
    }
    const Transition& t = s.transition;
    std::memcpy(&c.state[i * S], t.state.data(), S * sizeof(float));
    std::memcpy(&c.next_state[i * S], t.next_state.data(), S * sizeof(float));
    std::memcpy(&c.action[i * A], t.action.data(), A * sizeof(float));
    c.reward[i] = t.reward;
    c.objects[i] = static_cast<std::uint8_t>(t.num_object_rows);
    c.arguments[i] = static_cast<std::uint8_t>(t.num_argument_rows);
    c.failure[i] = s.failure;
    c.call[i] = static_cast<std::int32_t>(s.call);
    c.scene_seed[i] = static_cast<std::int64_t>(s.scene_seed);
  }
  const std::map<std::string, std::string> metadata{{"format", kDatasetShardFormat},
                                                    {"version", std::to_string(kDatasetShardVersion)},
                                                    {"primitive", info.primitive},
                                                    {"shard_index", std::to_string(info.shard_index)}};
  const std::vector<TensorView> views = c.views();
  std::string bytes = encode_safetensors_header(views, metadata);
  for (const TensorView& v : views) {
    bytes.append(static_cast<const char*>(v.data), static_cast<std::size_t>(numel(v.shape)) * dtype_size(v.dtype));
  }
  const std::string checksum = fnv1a64_hex(bytes.data(), bytes.size());
  const ModelPaths paths = model_paths(stem);
  // An old manifest goes first, so that no manifest ever describes a tensor file it was not written with.
  std::error_code ignored;
  fs::remove(paths.manifest, ignored);
  write_file_atomically(paths.weights, bytes);
  write_file_atomically(paths.manifest,
                        manifest_json(info, samples, weights_name(stem), bytes.size(), checksum).dump(2) + "\n");
}

DatasetShardInfo read_dataset_shard_info(const std::string& stem, const std::string& expected_primitive) {
  const std::string path = model_paths(stem).manifest;
  return info_from_manifest(read_manifest_json(path), path, expected_primitive);
}

DatasetShard read_dataset_shard(const std::string& stem, const std::string& expected_primitive) {
  const ModelPaths paths = model_paths(stem);
  const OJson j = read_manifest_json(paths.manifest);
  DatasetShard shard;
  shard.info = info_from_manifest(j, paths.manifest, expected_primitive);
  std::size_t samples = 0, bytes = 0;
  std::string checksum;
  try {
    samples = j.at("samples").get<std::size_t>();
    bytes = j.at("tensors").at("bytes").get<std::size_t>();
    checksum = j.at("tensors").at("fnv1a64").get<std::string>();
  } catch (const nlohmann::json::exception& e) {
    throw FileFormatError(paths.manifest + ": malformed dataset shard manifest: " + e.what());
  }
  if (!fs::exists(paths.weights)) throw FileFormatError(paths.weights + ": missing (its manifest exists)");
  std::string data = read_file(paths.weights);
  if (data.size() != bytes) {
    throw FileFormatError(paths.weights + ": " + std::to_string(data.size()) + " bytes, the manifest records " +
                          std::to_string(bytes) + " (truncated or replaced)");
  }
  if (fnv1a64_hex(data.data(), data.size()) != checksum) {
    throw FileFormatError(paths.weights + ": checksum mismatch (the file is corrupt)");
  }
  const SafetensorsFile file = SafetensorsFile::parse(std::move(data), paths.weights);
  if (file.metadata().count("format") == 0 || file.metadata("format") != kDatasetShardFormat) {
    throw FileFormatError(paths.weights + ": not a dataset shard tensor file");
  }
  Columns c;
  c.resize(samples);
  const auto n = static_cast<std::int64_t>(samples);
  // copy_to names the tensor and the expected shape on a mismatch: sizes inconsistent with the manifest.
  file.copy_to("state", DType::kF32, {n, S}, c.state.data());
  file.copy_to("next_state", DType::kF32, {n, S}, c.next_state.data());
  file.copy_to("action", DType::kF32, {n, A}, c.action.data());
  file.copy_to("reward", DType::kF32, {n}, c.reward.data());
  file.copy_to("num_object_rows", DType::kU8, {n}, c.objects.data());
  file.copy_to("num_argument_rows", DType::kU8, {n}, c.arguments.data());
  file.copy_to("call", DType::kI32, {n}, c.call.data());
  file.copy_to("scene_seed", DType::kI64, {n}, c.scene_seed.data());
  file.copy_to("failure", DType::kU8, {n}, c.failure.data());
  shard.samples.resize(samples);
  for (std::size_t i = 0; i < samples; ++i) {
    DatasetSample& s = shard.samples[i];
    Transition& t = s.transition;
    std::memcpy(t.state.data(), &c.state[i * S], S * sizeof(float));
    std::memcpy(t.next_state.data(), &c.next_state[i * S], S * sizeof(float));
    std::memcpy(t.action.data(), &c.action[i * A], A * sizeof(float));
    t.reward = c.reward[i];
    t.num_object_rows = c.objects[i];
    t.num_argument_rows = c.arguments[i];
    s.call = static_cast<std::uint32_t>(c.call[i]);
    s.scene_seed = static_cast<std::uint64_t>(c.scene_seed[i]);
    s.failure = c.failure[i];
    if (const std::string p = sample_problem(s, shard.info); !p.empty()) {
      throw FileFormatError(paths.weights + ": sample " + std::to_string(i) + ": " + p);
    }
  }
  return shard;
}

bool dataset_shard_complete(const std::string& stem) {
  try {
    const ModelPaths paths = model_paths(stem);
    const OJson j = read_manifest_json(paths.manifest);
    info_from_manifest(j, paths.manifest, "");
    std::error_code ec;
    const auto size = fs::file_size(paths.weights, ec);
    return !ec && size == j.at("tensors").at("bytes").get<std::uintmax_t>();
  } catch (const std::exception&) {
    return false;
  }
}

std::vector<std::string> list_dataset_shards(const std::string& data_dir, const std::string& primitive) {
  if (!fs::is_directory(data_dir)) throw FileFormatError(data_dir + ": no such data directory");
  const fs::path dir = fs::path(data_dir) / primitive;
  if (!fs::is_directory(dir)) {
    throw FileFormatError(dir.string() + ": no such directory (no shards of '" + primitive + "' in " + data_dir + ")");
  }
  static const std::regex kManifest("shard_([0-9]{5,10})\\.json");
  std::vector<std::pair<std::uint64_t, std::string>> found;
  for (const auto& entry : fs::directory_iterator(dir)) {
    std::smatch m;
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file() && std::regex_match(name, m, kManifest)) {
      found.emplace_back(std::stoull(m[1].str()), (dir / name.substr(0, name.size() - 5)).string());
    }
  }
  std::sort(found.begin(), found.end());
  std::vector<std::string> stems;
  for (auto& f : found) stems.push_back(std::move(f.second));
  return stems;
}

}  // namespace stap::nn
