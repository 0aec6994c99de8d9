// Every model file committed under models/ (found at test time in the source tree) loads, and saving what was
// loaded keeps every value: manifests through ModelManifest, safetensors headers byte for byte.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "stap_nn/file_io.hpp"
#include "stap_nn/model_file.hpp"
#include "stap_nn/safetensors.hpp"
#include "stap_nn/scod_cache.hpp"

#ifndef STAP_SOURCE_MODELS_DIR
#error "the build passes the source tree's models/ directory"
#endif

namespace stap::nn {
namespace {

namespace fs = std::filesystem;

// Model files: a manifest `<stem>.json` and its weights `<stem>.safetensors` side by side (other JSON under
// models/, e.g. the evaluation summaries, is not a model).
std::vector<fs::path> committed_files(const std::string& extension) {
  std::vector<fs::path> out;
  for (const auto& entry : fs::recursive_directory_iterator(STAP_SOURCE_MODELS_DIR)) {
    if (!entry.is_regular_file() || entry.path().extension() != extension) continue;
    fs::path json = entry.path(), weights = entry.path();
    json.replace_extension(".json");
    weights.replace_extension(".safetensors");
    if (fs::exists(json) && fs::exists(weights)) out.push_back(entry.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Same structure, same key order, same kind of number, doubles bit for bit (== would let -0.0 equal 0.0).
void expect_identical(const Json& a, const Json& b, const std::string& where) {
  ASSERT_EQ(a.type_name(), std::string(b.type_name())) << where;
  if (a.is_number_float()) {
    const double x = a.get<double>(), y = b.get<double>();
    EXPECT_EQ(std::memcmp(&x, &y, sizeof x), 0) << where << ": " << a.dump() << " vs " << b.dump();
  } else if (a.is_object()) {
    ASSERT_EQ(a.size(), b.size()) << where;
    auto ib = b.begin();
    for (auto ia = a.begin(); ia != a.end(); ++ia, ++ib) {
      ASSERT_EQ(ia.key(), ib.key()) << where;
      expect_identical(ia.value(), ib.value(), where + "." + ia.key());
    }
  } else if (a.is_array()) {
    ASSERT_EQ(a.size(), b.size()) << where;
    for (std::size_t i = 0; i < a.size(); ++i) expect_identical(a[i], b[i], where + "[" + std::to_string(i) + "]");
  } else {
    EXPECT_EQ(a, b) << where;
  }
}

TEST(CommittedModels, EveryManifestLoadsAndSavesEveryValue) {
  const std::vector<fs::path> manifests = committed_files(".json");
  ASSERT_GE(manifests.size(), 12u) << "sac, dynamics and ensemble manifests of the four skills in "
                                   << STAP_SOURCE_MODELS_DIR;
  for (const fs::path& path : manifests) {
    SCOPED_TRACE(path.string());
    const Json original = Json::parse(read_file(path.string()));
    const ModelManifest manifest = ModelManifest::from_json(original, path.string());
    EXPECT_EQ(read_manifest((path.parent_path() / path.stem()).string()).to_json(), manifest.to_json());

    // Save (the text save_model writes) and read back.
    const Json saved = Json::parse(manifest.to_json().dump(2) + "\n");
    expect_identical(original, saved, path.filename().string());
    const ModelManifest again = ModelManifest::from_json(saved, "saved " + path.string());
    expect_identical(again.to_json(), manifest.to_json(), "reloaded " + path.filename().string());
    EXPECT_TRUE(same_normalization(again.normalization, manifest.normalization));

    // The weights it names load, checksum included (no expectations: every network the manifest lists).
    const LoadedModel model = load_model((path.parent_path() / path.stem()).string(), ModelExpectations{});
    EXPECT_EQ(model.networks.size(), manifest.networks.size());
  }
}

TEST(CommittedModels, EverySafetensorsHeaderIsRewrittenByteForByte) {
  const std::vector<fs::path> files = committed_files(".safetensors");
  ASSERT_GE(files.size(), 12u);
  for (const fs::path& path : files) {
    SCOPED_TRACE(path.string());
    const std::string bytes = read_file(path.string());
    const SafetensorsFile file = SafetensorsFile::parse(bytes, path.string());
    std::vector<TensorView> tensors;
    for (const std::string& name : file.tensor_names()) {
      const SafetensorsFile::Entry& e = file.entry(name);
      tensors.push_back({name, e.dtype, e.shape, file.data(name)});
    }
    const std::string header = encode_safetensors_header(tensors, file.metadata());
    ASSERT_LE(header.size(), bytes.size());
    EXPECT_EQ(bytes.substr(0, header.size()), header) << "offsets, shapes and metadata written as they were read";
  }
}

// Every skill of both libraries (a directory with sac.json) ships the subset its SCOD factors are fitted from,
// small (≤ 5 MB a skill), and models/ stays within its 50 MB.
TEST(CommittedModels, EverySkillHasASmallScodCalibrationSubset) {
  std::uintmax_t total = 0;
  int skills = 0;
  for (const auto& entry : fs::recursive_directory_iterator(STAP_SOURCE_MODELS_DIR)) {
    if (!entry.is_regular_file()) continue;
    total += entry.file_size();
    if (entry.path().filename() != "sac.json") continue;
    ++skills;
    const fs::path subset = entry.path().parent_path() / kScodCalibrationFile;
    SCOPED_TRACE(subset.string());
    ASSERT_TRUE(fs::is_regular_file(subset));
    EXPECT_LE(fs::file_size(subset), 5u << 20);
    EXPECT_GE(load_scod_calibration(subset.string(), kStateDimension + kActionDimension).rows(), 1000);
  }
  EXPECT_GE(skills, 7) << "the SAC library's four skills and the dataset library's three";
  EXPECT_LE(total, 50u << 20) << "models/ is " << total << " bytes";
}

}  // namespace
}  // namespace stap::nn
