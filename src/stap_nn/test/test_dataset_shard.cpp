#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "dataset_fixture.hpp"
#include "stap_core/errors.hpp"
#include "stap_nn/dataset_shard.hpp"
#include "stap_nn/file_io.hpp"

namespace stap::nn {
namespace {

using test::TempDir;
using OJson = nlohmann::ordered_json;
namespace fs = std::filesystem;

// Runs `f`, expects a FileFormatError whose message contains every one of `parts`.
template <class F>
void expect_file_error(F&& f, const std::vector<std::string>& parts) {
  try {
    f();
    ADD_FAILURE() << "no FileFormatError";
  } catch (const FileFormatError& e) {
    for (const std::string& p : parts) EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
  }
}

std::string write_one(const TempDir& dir, std::size_t n = 50, std::uint32_t index = 3) {
  fs::create_directories(fs::path(dir.path()) / "pick");
  const std::string stem = dataset_shard_stem(dir.path(), "pick", index);
  write_dataset_shard(stem, test::synthetic_info("pick", index), test::synthetic_samples(n, 7));
  return stem;
}

TEST(DatasetShard, StemNamesThePrimitiveAndAFiveDigitIndex) {
  EXPECT_EQ(dataset_shard_stem("data", "pick", 7), "data/pick/shard_00007");
  EXPECT_EQ(dataset_shard_stem("/d/", "push", 123456), "/d/push/shard_123456");
}

TEST(DatasetShard, RoundTripKeepsEverySampleAndInfoField) {
  TempDir dir;
  const std::string stem = write_one(dir);
  const DatasetShard shard = read_dataset_shard(stem, "pick");
  const auto expected = test::synthetic_samples(50, 7);
  ASSERT_EQ(shard.samples.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_TRUE(shard.samples[i] == expected[i]) << i;
  const DatasetShardInfo info = test::synthetic_info("pick", 3);
  EXPECT_EQ(shard.info.primitive, "pick");
  EXPECT_EQ(shard.info.shard_index, 3u);
  EXPECT_EQ(shard.info.seed, info.seed);
  EXPECT_EQ(shard.info.environment.skill, "pick");
  EXPECT_EQ(shard.info.environment.simulator_preset, "test");
  EXPECT_EQ(shard.info.environment.state_layout, kStateLayoutId);
  EXPECT_EQ(shard.info.environment.normalization.high, info.environment.normalization.high);
  EXPECT_EQ(shard.info.symbolic_states, info.symbolic_states);
  EXPECT_EQ(shard.info.calls, info.calls);
  EXPECT_EQ(shard.info.call_symbolic_state, info.call_symbolic_state);
  EXPECT_EQ(shard.info.failure_reasons, info.failure_reasons);
  EXPECT_EQ(shard.info.generator, info.generator);
  EXPECT_TRUE(dataset_shard_complete(stem));
}

TEST(DatasetShard, ManifestCountsSuccessesPerCallAndFailures) {
  TempDir dir;
  const std::string stem = write_one(dir);
  const auto samples = test::synthetic_samples(50, 7);
  std::int64_t successes = 0, call1 = 0, call1_ok = 0, collisions = 0;
  for (const auto& s : samples) {
    successes += s.transition.reward == 1.0f;
    call1 += s.call == 1;
    call1_ok += s.call == 1 && s.transition.reward == 1.0f;
    collisions += s.failure == 1;
  }
  const OJson m = OJson::parse(read_file(stem + ".json"));
  EXPECT_EQ(m.at("format"), "stap.dataset_shard");
  EXPECT_EQ(m.at("version"), kDatasetShardVersion);
  EXPECT_EQ(m.at("samples"), 50);
  EXPECT_EQ(m.at("successes"), successes);
  EXPECT_EQ(m.at("per_call").at(1).at("call"), "pick(blue_box, table)");
  EXPECT_EQ(m.at("per_call").at(1).at("count"), call1);
  EXPECT_EQ(m.at("per_call").at(1).at("successes"), call1_ok);
  EXPECT_EQ(m.at("failure_counts").at("none"), successes);
  EXPECT_EQ(m.at("failure_counts").at("collision"), collisions);
  EXPECT_EQ(m.at("tensors").at("file"), "shard_00003.safetensors");
  EXPECT_EQ(m.at("tensors").at("bytes"), fs::file_size(stem + ".safetensors"));
  EXPECT_TRUE(m.contains("git_revision"));
}

TEST(DatasetShard, SameInputsGiveIdenticalBytes) {
  TempDir a, b;
  const std::string sa = write_one(a), sb = write_one(b);
  EXPECT_EQ(read_file(sa + ".safetensors"), read_file(sb + ".safetensors"));
  EXPECT_EQ(read_file(sa + ".json"), read_file(sb + ".json"));
  // Rewriting a shard in place gives the same bytes and leaves no temporary files.
  write_one(a);
  EXPECT_EQ(read_file(sa + ".json"), read_file(sb + ".json"));
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(fs::path(a.path()) / "pick")) files += e.is_regular_file();
  EXPECT_EQ(files, 2u);
}

TEST(DatasetShard, AnEmptyShardRoundTrips) {
  TempDir dir;
  const std::string stem = write_one(dir, 0);
  EXPECT_TRUE(read_dataset_shard(stem, "pick").samples.empty());
}

TEST(DatasetShard, ListsShardsSortedByIndexAndOnlyManifests) {
  TempDir dir;
  fs::create_directories(fs::path(dir.path()) / "pull");
  for (std::uint32_t k : {12u, 2u, 100000u}) {
    write_dataset_shard(dataset_shard_stem(dir.path(), "pull", k), test::synthetic_info("pull", k),
                        test::synthetic_samples(3, k));
  }
  // A tensor file without its manifest (a run killed between the two) and a temporary are not shards.
  std::ofstream(dataset_shard_stem(dir.path(), "pull", 5) + ".safetensors") << "x";
  std::ofstream(dataset_shard_stem(dir.path(), "pull", 6) + ".json.tmp.123") << "x";
  const auto stems = list_dataset_shards(dir.path(), "pull");
  ASSERT_EQ(stems.size(), 3u);
  EXPECT_EQ(stems[0], dataset_shard_stem(dir.path(), "pull", 2));
  EXPECT_EQ(stems[1], dataset_shard_stem(dir.path(), "pull", 12));
  EXPECT_EQ(stems[2], dataset_shard_stem(dir.path(), "pull", 100000));
  EXPECT_FALSE(dataset_shard_complete(dataset_shard_stem(dir.path(), "pull", 5)));
}

TEST(DatasetShard, MissingDirectoriesAreNamed) {
  TempDir dir;
  expect_file_error([&] { list_dataset_shards(dir.file("nowhere"), "pick"); }, {dir.file("nowhere"), "no such"});
  expect_file_error([&] { list_dataset_shards(dir.path(), "push"); }, {dir.file("push"), "no such directory"});
}

TEST(DatasetShard, MissingShardIsNamed) {
  TempDir dir;
  const std::string stem = dataset_shard_stem(dir.path(), "pick", 0);
  expect_file_error([&] { read_dataset_shard(stem, "pick"); }, {stem + ".json", "missing"});
  EXPECT_FALSE(dataset_shard_complete(stem));
}

TEST(DatasetShard, OtherPrimitiveIsRefused) {
  TempDir dir;
  const std::string stem = write_one(dir);
  expect_file_error([&] { read_dataset_shard(stem, "place"); }, {stem + ".json", "'pick'", "'place'"});
}

// Rewrites one manifest field.
void edit_manifest(const std::string& stem, const std::function<void(OJson&)>& edit) {
  OJson m = OJson::parse(read_file(stem + ".json"));
  edit(m);
  write_file_atomically(stem + ".json", m.dump(2));
}

TEST(DatasetShard, OtherVersionAndOtherFormatAreRefused) {
  TempDir dir;
  const std::string stem = write_one(dir);
  edit_manifest(stem, [](OJson& m) { m["version"] = kDatasetShardVersion + 1; });
  expect_file_error([&] { read_dataset_shard(stem, "pick"); }, {stem + ".json", "version 2"});
  EXPECT_FALSE(dataset_shard_complete(stem));
  edit_manifest(stem, [](OJson& m) { m["format"] = "stap.model"; });
  expect_file_error([&] { read_dataset_shard(stem, "pick"); }, {stem + ".json", "not a dataset shard"});
  write_file_atomically(stem + ".json", "{ not json");
  expect_file_error([&] { read_dataset_shard(stem, "pick"); }, {stem + ".json", "not a dataset shard manifest"});
}

TEST(DatasetShard, TruncatedOrCorruptTensorFileIsRefused) {
  TempDir dir;
  const std::string stem = write_one(dir);
  const std::string path = stem + ".safetensors";
  std::string bytes = read_file(path);
  write_file_atomically(path, bytes.substr(0, bytes.size() - 10));
  expect_file_error([&] { read_dataset_shard(stem, "pick"); }, {path, "truncated"});
  EXPECT_FALSE(dataset_shard_complete(stem));
  bytes[bytes.size() - 100] ^= 0x40;
  write_file_atomically(path, bytes);
  expect_file_error([&] { read_dataset_shard(stem, "pick"); }, {path, "checksum"});
  fs::remove(path);
  expect_file_error([&] { read_dataset_shard(stem, "pick"); }, {path, "missing"});
  EXPECT_FALSE(dataset_shard_complete(stem));
}

TEST(DatasetShard, SampleCountInconsistentWithTensorsIsRefused) {
  TempDir dir;
  const std::string stem = write_one(dir);
  edit_manifest(stem, [](OJson& m) { m["samples"] = 51; });
  expect_file_error([&] { read_dataset_shard(stem, "pick"); }, {stem + ".safetensors", "shape [50, 96]", "[51, 96]"});
}

TEST(DatasetShard, InconsistentManifestIndicesAreRefused) {
  TempDir dir;
  const std::string stem = write_one(dir);
  edit_manifest(stem, [](OJson& m) { m["calls"] = OJson::array({"pick(red_box, table)"}); });
  expect_file_error([&] { read_dataset_shard(stem, "pick"); }, {stem + ".json", "call_symbolic_state"});
}

TEST(DatasetShard, WriteRejectsInconsistentInput) {
  TempDir dir;
  const std::string stem = dataset_shard_stem(dir.path(), "pick", 0);
  fs::create_directories(fs::path(dir.path()) / "pick");
  const DatasetShardInfo good = test::synthetic_info("pick");
  auto samples = test::synthetic_samples(5, 1);
  auto bad_info = good;
  bad_info.failure_reasons[0] = "collision";
  EXPECT_THROW(write_dataset_shard(stem, bad_info, samples), InvalidArgumentError);
  bad_info = good;
  bad_info.environment.skill = "place";
  EXPECT_THROW(write_dataset_shard(stem, bad_info, samples), InvalidArgumentError);
  auto bad = samples;
  bad[2].call = 3;
  EXPECT_THROW(write_dataset_shard(stem, good, bad), InvalidArgumentError);
  bad = samples;
  bad[2].failure = bad[2].transition.reward == 1.0f ? 1 : 0;  // label and failure disagree
  EXPECT_THROW(write_dataset_shard(stem, good, bad), InvalidArgumentError);
  bad = samples;
  bad[1].transition.num_argument_rows = 7;
  EXPECT_THROW(write_dataset_shard(stem, good, bad), InvalidArgumentError);
  EXPECT_FALSE(fs::exists(stem + ".json"));
  EXPECT_FALSE(fs::exists(stem + ".safetensors"));
}

}  // namespace
}  // namespace stap::nn
