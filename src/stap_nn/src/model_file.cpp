#include "stap_nn/model_file.hpp"

#include <set>
#include <sstream>

#include "stap_nn/build_info.hpp"
#include "stap_nn/file_io.hpp"
#include "stap_nn/safetensors.hpp"

namespace stap::nn {

Json to_json(const MlpArchitecture& a) {
  Json j = Json::object();
  j["input_size"] = a.input_size;
  j["hidden_sizes"] = a.hidden_sizes;
  j["output_size"] = a.output_size;
  j["hidden_activation"] = to_string(a.hidden_activation);
  j["output_activation"] = to_string(a.output_activation);
  return j;
}

MlpArchitecture architecture_from_json(const Json& j) {
  MlpArchitecture a;
  a.input_size = static_cast<int>(json_int(j.at("input_size")));
  for (const Json& h : json_array(j.at("hidden_sizes"))) a.hidden_sizes.push_back(static_cast<int>(json_int(h)));
  a.output_size = static_cast<int>(json_int(j.at("output_size")));
  a.hidden_activation = parse_activation(j.at("hidden_activation").get<std::string>());
  a.output_activation = parse_activation(j.at("output_activation").get<std::string>());
  return a;
}

bool same_normalization(const NormalizationTable& a, const NormalizationTable& b) {
  return a.low == b.low && a.high == b.high && a.empty_rows == b.empty_rows;
}

std::string normalization_name(const NormalizationTable& t) {
  NormalizationTable probe = t;
  probe.empty_rows = EmptyRows::kZero;
  std::string name = same_normalization(probe, NormalizationTable::head())        ? "head"
                     : same_normalization(probe, NormalizationTable::paper_era()) ? "paper_era"
                                                                                   : "custom";
  if (t.empty_rows == EmptyRows::kLikeReference) name += "+reference_empty_rows";
  return name;
}

Json to_json(const NormalizationTable& t) {
  Json j = Json::object();
  j["name"] = normalization_name(t);
  j["empty_rows"] = t.empty_rows == EmptyRows::kZero ? "zero" : "like_reference";
  j["low"] = t.low;
  j["high"] = t.high;
  return j;
}

NormalizationTable normalization_from_json(const Json& j) {
  NormalizationTable t;
  const std::string rows = j.at("empty_rows").get<std::string>();
  if (rows == "zero") {
    t.empty_rows = EmptyRows::kZero;
  } else if (rows == "like_reference") {
    t.empty_rows = EmptyRows::kLikeReference;
  } else {
    throw InvalidArgumentError("empty_rows must be 'zero' or 'like_reference', got '" + rows + "'");
  }
  const Json& low = json_array(j.at("low"));
  const Json& high = json_array(j.at("high"));
  if (low.size() != t.low.size() || high.size() != t.high.size()) {
    throw InvalidArgumentError("low and high need " + std::to_string(t.low.size()) + " values each");
  }
  for (std::size_t i = 0; i < t.low.size(); ++i) {
    t.low[i] = json_double(low[i]);
    t.high[i] = json_double(high[i]);
  }
  return t;
}

Json ModelManifest::to_json() const {
  Json j = Json::object();
  j["format"] = kFormat;
  j["format_version"] = kFormatVersion;
  j["kind"] = kind;
  j["skill"] = skill;
  Json nets = Json::array();
  for (const auto& n : networks) {
    Json e = Json::object();
    e["name"] = n.name;
    e["architecture"] = nn::to_json(n.architecture);
    nets.push_back(e);
  }
  j["networks"] = nets;
  Json state = Json::object();
  state["layout"] = state_layout;
  state["normalization"] = nn::to_json(normalization);
  j["state"] = state;
  j["simulator_preset"] = simulator_preset;
  j["settings"] = settings;
  j["training"] = training;
  j["git_revision"] = git_revision;
  j["metrics"] = metrics;
  Json weights = Json::object();
  weights["file"] = weights_file;
  weights["fnv1a64"] = weights_fnv1a64;
  j["weights"] = weights;
  return j;
}

ModelManifest ModelManifest::from_json(const Json& j, const std::string& source) {
  ModelManifest m;
  auto invalid = [&](const std::string& what) {
    return FileFormatError(source + ": not a valid model manifest: " + what);
  };
  try {
    json_object(j);
    const std::string format = j.at("format").get<std::string>();
    if (format != kFormat) throw invalid("format is '" + format + "', expected '" + kFormat + "'");
    const std::int64_t version = json_int(j.at("format_version"));
    if (version != kFormatVersion) {
      throw invalid("format_version is " + std::to_string(version) + ", this build reads " +
                    std::to_string(kFormatVersion));
    }
    m.kind = j.at("kind").get<std::string>();
    m.skill = j.at("skill").get<std::string>();
    for (const Json& e : json_array(j.at("networks"))) {
      m.networks.push_back({e.at("name").get<std::string>(), architecture_from_json(e.at("architecture"))});
    }
    const Json& state = j.at("state");
    m.state_layout = state.at("layout").get<std::string>();
    m.normalization = normalization_from_json(state.at("normalization"));
    m.simulator_preset = j.at("simulator_preset").get<std::string>();
    if (j.contains("settings")) m.settings = j.at("settings");
    if (j.contains("training")) m.training = j.at("training");
    if (j.contains("git_revision")) m.git_revision = j.at("git_revision").get<std::string>();
    if (j.contains("metrics")) m.metrics = j.at("metrics");
    const Json& weights = j.at("weights");
    m.weights_file = weights.at("file").get<std::string>();
    if (weights.contains("fnv1a64")) m.weights_fnv1a64 = weights.at("fnv1a64").get<std::string>();
  } catch (const Json::exception& e) {
    throw invalid(e.what());
  } catch (const std::invalid_argument& e) {  // InvalidArgumentError: activation names, the normalisation table
    throw invalid(e.what());
  }
  return m;
}

const NamedArchitecture* ModelManifest::find_network(const std::string& name) const {
  for (const auto& n : networks) {
    if (n.name == name) return &n;
  }
  return nullptr;
}

namespace {
std::string quoted(const std::string& s) { return "'" + s + "'"; }

std::string describe_table_difference(const NormalizationTable& file, const NormalizationTable& expected) {
  std::ostringstream out;
  out << "normalization: the file has " << normalization_name(file) << ", this build expects "
      << normalization_name(expected);
  if (file.empty_rows != expected.empty_rows) {
    out << " (empty rows " << (file.empty_rows == EmptyRows::kZero ? "zero" : "like_reference") << " vs "
        << (expected.empty_rows == EmptyRows::kZero ? "zero" : "like_reference") << ")";
  }
  for (std::size_t i = 0; i < file.low.size(); ++i) {
    if (file.low[i] != expected.low[i] || file.high[i] != expected.high[i]) {
      out << "; feature " << i << " range [" << file.low[i] << ", " << file.high[i] << "] vs [" << expected.low[i]
          << ", " << expected.high[i] << "]";
    }
  }
  return out.str();
}
}  // namespace

std::vector<std::string> manifest_differences(const ModelManifest& m, const ModelExpectations& e) {
  std::vector<std::string> out;
  auto compare = [&](const char* what, const std::optional<std::string>& expected, const std::string& actual) {
    if (expected && *expected != actual) {
      out.push_back(std::string(what) + ": the file has " + quoted(actual) + ", this build expects " +
                    quoted(*expected));
    }
  };
  compare("kind", e.kind, m.kind);
  compare("skill", e.skill, m.skill);
  compare("state layout", e.state_layout, m.state_layout);
  if (e.normalization && !same_normalization(*e.normalization, m.normalization)) {
    out.push_back(describe_table_difference(m.normalization, *e.normalization));
  }
  compare("simulator preset", e.simulator_preset, m.simulator_preset);
  for (const auto& want : e.networks) {
    const NamedArchitecture* have = m.find_network(want.name);
    if (!have) {
      out.push_back("network " + quoted(want.name) + ": missing from the file");
    } else if (have->architecture != want.architecture) {
      out.push_back("network " + quoted(want.name) + ": the file has " + have->architecture.to_string() +
                    ", this build expects " + want.architecture.to_string());
    }
  }
  return out;
}

ModelPaths model_paths(const std::string& stem) { return {stem + ".safetensors", stem + ".json"}; }

namespace {
std::string file_name(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}
std::string directory_prefix(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}
}  // namespace

void save_model(const std::string& stem, ModelManifest manifest,
                const std::vector<std::pair<std::string, const MlpF*>>& networks) {
  const ModelPaths paths = model_paths(stem);
  std::set<std::string> names;
  manifest.networks.clear();
  std::vector<TensorView> tensors;
  for (const auto& [name, net] : networks) {
    if (!names.insert(name).second) throw InvalidArgumentError("save_model: duplicate network '" + name + "'");
    manifest.networks.push_back({name, net->architecture()});
    for (int l = 0; l < net->num_layers(); ++l) {
      const auto& a = net->architecture();
      tensors.push_back({name + "." + std::to_string(l) + ".weight", DType::kF32,
                         {a.layer_outputs(l), a.layer_inputs(l)}, net->parameters().data() + a.weight_offset(l)});
      tensors.push_back({name + "." + std::to_string(l) + ".bias", DType::kF32, {a.layer_outputs(l)},
                         net->parameters().data() + a.bias_offset(l)});
    }
  }
  write_safetensors(paths.weights, tensors, {{"format", ModelManifest::kFormat}});
  const std::string bytes = read_file(paths.weights);
  manifest.weights_file = file_name(paths.weights);
  manifest.weights_fnv1a64 = fnv1a64_hex(bytes.data(), bytes.size());
  if (manifest.git_revision.empty()) manifest.git_revision = build_git_revision();
  write_file_atomically(paths.manifest, manifest.to_json().dump(2) + "\n");
}

ModelManifest read_manifest(const std::string& stem) {
  const std::string path = model_paths(stem).manifest;
  Json j;
  try {
    j = Json::parse(read_file(path));
  } catch (const Json::exception& e) {  // parse_error, or out_of_range for a number that overflows
    throw FileFormatError(path + ": " + e.what());
  }
  return ModelManifest::from_json(j, path);
}

const MlpF& LoadedModel::network(const std::string& name) const {
  for (const auto& [n, net] : networks) {
    if (n == name) return net;
  }
  throw NotFoundError("model has no network '" + name + "'");
}

LoadedModel load_model(const std::string& stem, const ModelExpectations& expected) {
  LoadedModel out;
  out.manifest = read_manifest(stem);
  const std::vector<std::string> diffs = manifest_differences(out.manifest, expected);
  if (!diffs.empty()) {
    std::string message = "model " + stem + " does not match this build: ";
    for (std::size_t i = 0; i < diffs.size(); ++i) message += (i ? "; " : "") + diffs[i];
    throw ModelMismatchError(message);
  }
  const std::string weights_path = directory_prefix(model_paths(stem).manifest) + out.manifest.weights_file;
  std::string bytes = read_file(weights_path);
  if (!out.manifest.weights_fnv1a64.empty()) {
    const std::string sum = fnv1a64_hex(bytes.data(), bytes.size());
    if (sum != out.manifest.weights_fnv1a64) {
      throw FileFormatError(weights_path + ": checksum " + sum + " differs from the manifest's " +
                            out.manifest.weights_fnv1a64 + " (the weights do not belong to this manifest)");
    }
  }
  const SafetensorsFile file = SafetensorsFile::parse(std::move(bytes), weights_path);
  for (const auto& n : out.manifest.networks) {
    MlpF net(n.architecture);
    for (int l = 0; l < net.num_layers(); ++l) {
      const auto& a = n.architecture;
      file.copy_to(n.name + "." + std::to_string(l) + ".weight", DType::kF32, {a.layer_outputs(l), a.layer_inputs(l)},
                   net.parameters().data() + a.weight_offset(l));
      file.copy_to(n.name + "." + std::to_string(l) + ".bias", DType::kF32, {a.layer_outputs(l)},
                   net.parameters().data() + a.bias_offset(l));
    }
    out.networks.emplace_back(n.name, std::move(net));
  }
  return out;
}

}  // namespace stap::nn
