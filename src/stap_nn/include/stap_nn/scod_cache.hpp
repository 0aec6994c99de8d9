#pragma once

/// @file
/// SCOD factors of a library skill, regenerated from a committed calibration subset.
///
/// The factors are 4.6 M floats per Q-head (scod.hpp), too many for the library's 50 MB, so a skill directory
/// holds only `scod_calibration.safetensors`: N rows of critic inputs [Γ(s), a] (float32 tensor "inputs",
/// N × 100; `stap_train uncertainty SKILL --method scod` draws it, 2048 rows = 0.8 MB). The factors are fitted
/// from it with fit_scod (deterministic) on first use and cached outside git, as
/// `<cache>/<skill>-<hash of the key>.safetensors`. The key names the heads' parameters (checksum), the
/// calibration file (checksum) and the ScodConfig, so a cache made for other weights, another subset or other
/// settings is never used; the key is stored in the file and compared on load as well.

#include <map>
#include <string>
#include <vector>

#include "stap_nn/scod.hpp"

namespace stap::nn {

inline constexpr const char* kScodCalibrationFile = "scod_calibration.safetensors";
inline constexpr const char* kScodCalibrationTensor = "inputs";

/// $STAP_SCOD_CACHE, else $XDG_CACHE_HOME/stap/scod, else $HOME/.cache/stap/scod, else .cache/stap/scod.
std::string default_scod_cache_directory();

/// Writes a calibration subset (`inputs` N × input size) with `metadata` (how it was drawn).
void save_scod_calibration(const std::string& path, const MatrixF& inputs,
                           const std::map<std::string, std::string>& metadata);
/// @throws FileFormatError for a missing file or one without an N × `input_size` float32 "inputs" tensor.
MatrixF load_scod_calibration(const std::string& path, int input_size);

/// The cache key: format version, checksum of every head's parameters, of the calibration file's bytes,
/// and the config. @throws FileFormatError when the calibration file cannot be read.
std::string scod_cache_key(const std::vector<const MlpF*>& heads, const std::string& calibration_path,
                           const ScodConfig& config);

struct ScodCacheEntry {
  std::vector<ScodFactors> factors;  ///< one per head, in order
  std::string file;                  ///< the cache file
  bool regenerated = false;          ///< fitted now (no cache file had this key)
};

/// The factors of `heads` from `cache_directory` when a file there has this key, otherwise fitted on the
/// calibration subset and written (atomically: a temporary file renamed into place, so a concurrent first
/// use never reads half a file). A file with the right name and another key (stale) is refitted and replaced.
ScodCacheEntry load_or_fit_scod(const std::string& skill, const std::vector<const MlpF*>& heads,
                                const std::string& calibration_path, const ScodConfig& config,
                                const std::string& cache_directory, ThreadPool* pool = nullptr);

}  // namespace stap::nn
