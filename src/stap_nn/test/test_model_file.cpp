#include <gtest/gtest.h>

#include <unistd.h>

#include <cstring>
#include <filesystem>

#include "stap_core/environment.hpp"
#include "stap_nn/file_io.hpp"
#include "stap_nn/model_file.hpp"
#include "stap_nn/random.hpp"
#include "stap_nn/safetensors.hpp"

namespace stap::nn {
namespace {

class TempDir {
 public:
  TempDir() {
    path_ = std::filesystem::temp_directory_path() /
            ("stap_nn_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter_++));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  static inline int counter_ = 0;
  std::filesystem::path path_;
};

MlpArchitecture critic_arch() {
  MlpArchitecture a;
  a.input_size = 100;
  a.hidden_sizes = {256, 256};
  a.output_size = 1;
  return a;
}

TEST(Safetensors, WritesTheFormatByteForByte) {
  TempDir dir;
  const float w[6] = {1, 2, 3, 4, 5, 6};
  const std::uint8_t flags[3] = {7, 8, 9};
  write_safetensors(dir.file("t.safetensors"),
                    {{"a.weight", DType::kF32, {2, 3}, w}, {"flags", DType::kU8, {3}, flags}}, {{"k", "v"}});
  const std::string bytes = read_file(dir.file("t.safetensors"));
  std::uint64_t n = 0;
  std::memcpy(&n, bytes.data(), 8);
  EXPECT_EQ((8 + n) % 8, 0u);  // data starts 8-byte aligned
  const std::string header = bytes.substr(8, n);
  EXPECT_EQ(header.substr(0, header.find_last_not_of(' ') + 1),
            R"({"__metadata__":{"k":"v"},"a.weight":{"dtype":"F32","shape":[2,3],"data_offsets":[0,24]},)"
            R"("flags":{"dtype":"U8","shape":[3],"data_offsets":[24,27]}})");
  ASSERT_EQ(bytes.size(), 8 + n + 27);
  EXPECT_EQ(std::memcmp(bytes.data() + 8 + n, w, 24), 0);
  // No temporary left behind.
  EXPECT_FALSE(std::filesystem::exists(dir.file("t.safetensors.tmp." + std::to_string(::getpid()))));

  const SafetensorsFile f = SafetensorsFile::read(dir.file("t.safetensors"));
  EXPECT_EQ(f.metadata("k"), "v");
  EXPECT_EQ(f.tensor_names(), (std::vector<std::string>{"a.weight", "flags"}));
  EXPECT_EQ(f.floats("a.weight"), std::vector<float>(w, w + 6));
  float out[6];
  EXPECT_THROW(f.copy_to("a.weight", DType::kF32, {3, 2}, out), FileFormatError);
  EXPECT_THROW(f.copy_to("a.weight", DType::kF64, {2, 3}, out), FileFormatError);
  EXPECT_THROW(f.copy_to("missing", DType::kF32, {2, 3}, out), FileFormatError);
  EXPECT_THROW(f.metadata("missing"), FileFormatError);
}

TEST(Safetensors, RejectsDamagedFiles) {
  const float w[2] = {1, 2};
  const std::string good = encode_safetensors_header({{"x", DType::kF32, {2}, w}}, {}) + std::string(8, '\0');
  EXPECT_NO_THROW(SafetensorsFile::parse(good, "good"));
  EXPECT_THROW(SafetensorsFile::parse(good.substr(0, 5), "short"), FileFormatError);
  EXPECT_THROW(SafetensorsFile::parse(good.substr(0, good.size() - 1), "truncated data"), FileFormatError);
  std::string huge = good;
  const std::uint64_t big = 1ull << 40;
  std::memcpy(huge.data(), &big, 8);
  EXPECT_THROW(SafetensorsFile::parse(huge, "header length"), FileFormatError);
  auto with_header = [](const std::string& json, std::size_t data) {
    std::string s(8, '\0');
    const std::uint64_t n = json.size();
    std::memcpy(s.data(), &n, 8);
    return s + json + std::string(data, '\0');
  };
  EXPECT_THROW(SafetensorsFile::parse(with_header(R"({"x":{"dtype":"BF16","shape":[2],"data_offsets":[0,4]}})", 4), "dtype"),
               FileFormatError);
  EXPECT_THROW(SafetensorsFile::parse(with_header(R"({"x":{"dtype":"F32","shape":[3],"data_offsets":[0,8]}})", 8), "size"),
               FileFormatError);
  EXPECT_THROW(SafetensorsFile::parse(with_header(R"({"x":{"dtype":"F32","shape":[2],"data_offsets":[0,8]},)"
                                                  R"("y":{"dtype":"F32","shape":[1],"data_offsets":[4,8]}})",
                                                  8),
                                      "overlap"),
               FileFormatError);
  EXPECT_THROW(SafetensorsFile::parse(with_header(R"({"__metadata__":{"a":1}})", 0), "metadata"), FileFormatError);
  EXPECT_THROW(SafetensorsFile::parse(with_header("{not json", 0), "json"), FileFormatError);
  try {
    SafetensorsFile::parse(good.substr(0, good.size() - 1), "models/x.safetensors");
    FAIL();
  } catch (const FileFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("models/x.safetensors"), std::string::npos);
  }
  EXPECT_THROW(encode_safetensors_header({{"x", DType::kF32, {2}, w}, {"x", DType::kF32, {2}, w}}, {}),
               InvalidArgumentError);
}

ModelManifest example_manifest() {
  ModelManifest m;
  m.kind = "sac_skill";
  m.skill = "pick";
  m.state_layout = kStateLayoutId;
  m.normalization = NormalizationTable::head();
  m.simulator_preset = "head";
  m.training["seed"] = 3;
  m.metrics["success_rate"] = 0.75;
  return m;
}

TEST(ModelFile, SaveLoadRoundTripIsBitExact) {
  TempDir dir;
  Rng rng(42);
  MlpF critic(critic_arch());
  critic.initialize_orthogonal(rng);
  for (Eigen::Index i = 0; i < critic.num_parameters(); i += 7) critic.parameters()[i] = static_cast<float>(standard_normal(rng));
  MlpArchitecture actor_arch = critic_arch();
  actor_arch.input_size = 96;
  actor_arch.output_size = 8;
  MlpF actor(actor_arch);
  actor.initialize_orthogonal(rng);

  const std::string stem = dir.file("pick");
  save_model(stem, example_manifest(), {{"actor", &actor}, {"critic.0", &critic}});
  EXPECT_TRUE(std::filesystem::exists(stem + ".safetensors"));
  EXPECT_TRUE(std::filesystem::exists(stem + ".json"));

  ModelExpectations expect;
  expect.kind = "sac_skill";
  expect.state_layout = kStateLayoutId;
  expect.normalization = NormalizationTable::head();
  expect.simulator_preset = "head";
  expect.networks = {{"actor", actor_arch}, {"critic.0", critic_arch()}};
  const LoadedModel loaded = load_model(stem, expect);
  EXPECT_EQ(loaded.network("actor").parameters(), actor.parameters());  // bit-exact
  EXPECT_EQ(loaded.network("critic.0").parameters(), critic.parameters());
  EXPECT_EQ(loaded.network("critic.0").architecture(), critic_arch());
  EXPECT_EQ(loaded.manifest.skill, "pick");
  EXPECT_EQ(loaded.manifest.training.at("seed").get<std::int64_t>(), 3);
  EXPECT_EQ(loaded.manifest.metrics.at("success_rate").get<double>(), 0.75);
  EXPECT_FALSE(loaded.manifest.git_revision.empty());
  EXPECT_EQ(loaded.manifest.weights_file, "pick.safetensors");
  EXPECT_THROW(loaded.network("critic.1"), NotFoundError);

  // The tensors use the PyTorch layout and names: critic.0.<l>.weight [out, in], .bias [out].
  const SafetensorsFile f = SafetensorsFile::read(stem + ".safetensors");
  EXPECT_EQ(f.entry("critic.0.0.weight").shape, (std::vector<std::int64_t>{256, 100}));
  EXPECT_EQ(f.entry("critic.0.2.weight").shape, (std::vector<std::int64_t>{1, 256}));
  EXPECT_EQ(f.entry("critic.0.1.bias").shape, (std::vector<std::int64_t>{256}));
  EXPECT_EQ(f.entry("actor.2.bias").shape, (std::vector<std::int64_t>{8}));
  const std::vector<float> w0 = f.floats("critic.0.0.weight");
  EXPECT_EQ(w0[1 * 100 + 5], critic.weight(0)(1, 5));  // row-major [out, in]

  // Saving the loaded model again gives identical bytes.
  save_model(dir.file("again"), loaded.manifest, {{"actor", &loaded.network("actor")}, {"critic.0", &loaded.network("critic.0")}});
  EXPECT_EQ(read_file(dir.file("again.safetensors")), read_file(stem + ".safetensors"));
}

TEST(ModelFile, MismatchIsRefusedWithEveryReason) {
  TempDir dir;
  MlpF critic(critic_arch());
  const std::string stem = dir.file("m");
  save_model(stem, example_manifest(), {{"critic.0", &critic}});

  ModelExpectations expect;
  expect.state_layout = "stap.state.v2:something-else";
  expect.normalization = NormalizationTable::paper_era();
  expect.simulator_preset = "paper_era";
  MlpArchitecture wider = critic_arch();
  wider.hidden_sizes = {512, 512};
  expect.networks = {{"critic.0", wider}, {"critic.1", critic_arch()}};
  try {
    load_model(stem, expect);
    FAIL() << "a mismatching model loaded";
  } catch (const ModelMismatchError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("state layout: the file has '" + std::string(kStateLayoutId) +
                        "', this build expects 'stap.state.v2:something-else'"),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("normalization: the file has head, this build expects paper_era"), std::string::npos) << what;
    EXPECT_NE(what.find("feature 6 range [0, 0.4] vs [0, 0.1]"), std::string::npos) << what;
    EXPECT_NE(what.find("simulator preset: the file has 'head', this build expects 'paper_era'"), std::string::npos)
        << what;
    EXPECT_NE(what.find("network 'critic.0': the file has 100-256-256-1 relu/identity, this build expects "
                        "100-512-512-1 relu/identity"),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("network 'critic.1': missing from the file"), std::string::npos) << what;
  }
  // Empty-row rule alone.
  ModelExpectations rows;
  NormalizationTable t = NormalizationTable::head();
  t.empty_rows = EmptyRows::kLikeReference;
  rows.normalization = t;
  try {
    load_model(stem, rows);
    FAIL();
  } catch (const ModelMismatchError& e) {
    EXPECT_NE(std::string(e.what()).find("empty rows zero vs like_reference"), std::string::npos) << e.what();
  }
  // Matching expectations load.
  ModelExpectations ok;
  ok.skill = "pick";
  ok.networks = {{"critic.0", critic_arch()}};
  EXPECT_NO_THROW(load_model(stem, ok));
}

TEST(ModelFile, DetectsSwappedOrDamagedWeights) {
  TempDir dir;
  MlpF a(critic_arch()), b(critic_arch());
  Rng rng(1);
  b.initialize_orthogonal(rng);
  save_model(dir.file("a"), example_manifest(), {{"critic.0", &a}});
  save_model(dir.file("b"), example_manifest(), {{"critic.0", &b}});
  std::filesystem::copy_file(dir.file("b.safetensors"), dir.file("a.safetensors"),
                             std::filesystem::copy_options::overwrite_existing);
  try {
    load_model(dir.file("a"), {});
    FAIL();
  } catch (const FileFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("checksum"), std::string::npos) << e.what();
  }
  EXPECT_THROW(load_model(dir.file("missing"), {}), FileFormatError);
  write_file_atomically(dir.file("bad.json"), "{\"format\": \"stap.model\", \"format_version\": 99}");
  try {
    read_manifest(dir.file("bad"));
    FAIL();
  } catch (const FileFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("format_version is 99"), std::string::npos) << e.what();
  }
}

TEST(ModelFile, ManifestJsonRoundTrip) {
  ModelManifest m = example_manifest();
  m.networks = {{"critic.0", critic_arch()}};
  m.normalization = NormalizationTable::paper_era();
  m.normalization.empty_rows = EmptyRows::kLikeReference;
  m.settings["log_std_min"] = -5.0;
  const ModelManifest back = ModelManifest::from_json(Json::parse(m.to_json().dump(2)), "test");
  EXPECT_EQ(back.to_json(), m.to_json());
  EXPECT_TRUE(same_normalization(back.normalization, m.normalization));
  EXPECT_EQ(normalization_name(m.normalization), "paper_era+reference_empty_rows");
  EXPECT_EQ(to_json(critic_arch()).dump(),
            R"({"input_size":100,"hidden_sizes":[256,256],"output_size":1,"hidden_activation":"relu",)"
            R"("output_activation":"identity"})");
}

TEST(AtomicFileWriter, LeavesTheOldFileUntilCommit) {
  TempDir dir;
  const std::string path = dir.file("f.txt");
  write_file_atomically(path, "old");
  {
    AtomicFileWriter w(path);
    w.write("new contents");
    EXPECT_EQ(read_file(path), "old");
    // Destroyed without commit: as if the process died before the rename.
  }
  EXPECT_EQ(read_file(path), "old");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.file("")), std::filesystem::directory_iterator()), 1);
  AtomicFileWriter w(path);
  w.write(std::string(3 << 20, 'x'));  // larger than the buffer
  w.commit();
  EXPECT_EQ(read_file(path).size(), 3u << 20);
}

}  // namespace
}  // namespace stap::nn
