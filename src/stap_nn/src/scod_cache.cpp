#include "stap_nn/scod_cache.hpp"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>

#include "stap_nn/file_io.hpp"
#include "stap_nn/json_config.hpp"
#include "stap_nn/safetensors.hpp"

namespace stap::nn {

namespace fs = std::filesystem;

std::string default_scod_cache_directory() {
  if (const char* c = std::getenv("STAP_SCOD_CACHE"); c && *c) return c;
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return std::string(x) + "/stap/scod";
  if (const char* h = std::getenv("HOME"); h && *h) return std::string(h) + "/.cache/stap/scod";
  return ".cache/stap/scod";
}

void save_scod_calibration(const std::string& path, const MatrixF& inputs,
                           const std::map<std::string, std::string>& metadata) {
  std::map<std::string, std::string> meta = metadata;
  meta["format"] = "stap.scod_calibration";
  write_safetensors(path, {{kScodCalibrationTensor, DType::kF32, {inputs.rows(), inputs.cols()}, inputs.data()}},
                    meta);
}

namespace {

void require_calibration(const std::string& path) {
  if (!fs::is_regular_file(path)) {
    throw FileFormatError(path + ": no SCOD calibration subset (stap_train uncertainty SKILL --method scod draws it)");
  }
}

}  // namespace

MatrixF load_scod_calibration(const std::string& path, int input_size) {
  require_calibration(path);
  const SafetensorsFile file = SafetensorsFile::read(path);
  const auto& shape = file.entry(kScodCalibrationTensor).shape;
  if (shape.size() != 2 || shape[0] < 1 || shape[1] != input_size) {
    throw FileFormatError(path + ": tensor '" + kScodCalibrationTensor + "' must be N × " +
                          std::to_string(input_size) + " with N ≥ 1");
  }
  MatrixF inputs(shape[0], shape[1]);
  file.copy_to(kScodCalibrationTensor, DType::kF32, shape, inputs.data());
  return inputs;
}

std::string scod_cache_key(const std::vector<const MlpF*>& heads, const std::string& calibration_path,
                           const ScodConfig& config) {
  std::string key = "stap.scod.v1";
  for (const MlpF* h : heads) {
    key += "|head " + h->architecture().to_string() + " " +
           fnv1a64_hex(h->parameters().data(), static_cast<std::size_t>(h->parameters().size()) * sizeof(float));
  }
  require_calibration(calibration_path);
  const std::string bytes = read_file(calibration_path);
  key += "|calibration " + fnv1a64_hex(bytes.data(), bytes.size());
  key += "|config " + config_to_json(config).dump();
  return key;
}

ScodCacheEntry load_or_fit_scod(const std::string& skill, const std::vector<const MlpF*>& heads,
                                const std::string& calibration_path, const ScodConfig& config,
                                const std::string& cache_directory, ThreadPool* pool) {
  const std::string key = scod_cache_key(heads, calibration_path, config);
  ScodCacheEntry entry;
  entry.file = (fs::path(cache_directory) / (skill + "-" + fnv1a64_hex(key.data(), key.size()) + ".safetensors")).string();
  try {
    if (load_scod_factors(entry.file, key, entry.factors) && entry.factors.size() == heads.size()) return entry;
  } catch (const FileFormatError&) {
    // A damaged cache file (e.g. a disk filled while it was written) is refitted like a missing one.
  }
  entry.factors.clear();
  const MatrixF inputs = load_scod_calibration(calibration_path, heads.at(0)->architecture().input_size);
  for (const MlpF* h : heads) entry.factors.push_back(fit_scod(*h, inputs, config, pool));
  fs::create_directories(cache_directory);
  const std::string tmp = entry.file + ".tmp." + std::to_string(::getpid());
  save_scod_factors(tmp, key, entry.factors);
  fs::rename(tmp, entry.file);
  entry.regenerated = true;
  return entry;
}

}  // namespace stap::nn
