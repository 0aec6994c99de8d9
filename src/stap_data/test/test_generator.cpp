#include "stap_data/generator.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "stap_core/errors.hpp"

namespace stap::data {
namespace {

DatasetGeneratorConfig tiny(const std::string& primitive, int shard_size = 12) {
  DatasetGeneratorConfig c;
  c.primitive = primitive;
  c.shard_size = shard_size;
  c.seed = 7;
  return c;
}

TEST(ShardGenerator, ShardIsDeterministicForItsIndex) {
  ShardGenerator a(tiny("pick"));
  ShardGenerator b(tiny("pick"));
  const GeneratedShard first = a.generate(3);
  const GeneratedShard again = b.generate(3);
  ASSERT_EQ(first.samples.size(), 12u);
  EXPECT_EQ(first.samples, again.samples);
  const GeneratedShard other = a.generate(4);
  EXPECT_NE(first.samples, other.samples);
}

TEST(ShardGenerator, SamplesAreConsistentLabelledExecutions) {
  ShardGenerator generator(tiny("place", 10));
  const GeneratedShard shard = generator.generate(0);
  ASSERT_EQ(shard.samples.size(), 10u);
  long executions = 0;
  for (const auto& [call, stats] : shard.calls) executions += stats.executions;
  EXPECT_EQ(executions, shard.progress.executions);
  for (const nn::DatasetSample& s : shard.samples) {
    EXPECT_EQ(s.transition.reward == 1.0f, s.failure == 0);
    EXPECT_LT(s.call, shard.info.calls.size());
    EXPECT_EQ(s.transition.num_argument_rows, 2);
    EXPECT_GE(s.transition.num_object_rows, 3);  // table, rack and the held object at least
    for (int i = 0; i < 4; ++i) EXPECT_LE(std::abs(s.transition.action[i]), 1.0f);
  }
}

TEST(ShardGenerator, BalanceDropsFailuresBeyondTheirShare) {
  DatasetGeneratorConfig c = tiny("pick", 6);
  c.max_failure_fraction = 0.0;  // successes only
  ShardGenerator generator(c);
  const GeneratedShard shard = generator.generate(1);
  ASSERT_EQ(shard.samples.size(), 6u);
  for (const nn::DatasetSample& s : shard.samples) EXPECT_EQ(s.transition.reward, 1.0f);
  EXPECT_EQ(shard.progress.successes, 6);
  EXPECT_EQ(shard.progress.executions, 6 + shard.progress.dropped_failures + shard.progress.scene_failures);
}

TEST(ShardGenerator, RunsOutOfBudgetWithAClearError) {
  DatasetGeneratorConfig c = tiny("push", 50);
  c.max_failure_fraction = 0.0;
  c.max_executions_per_sample = 1;  // 50 executions cannot all succeed
  ShardGenerator generator(c);
  try {
    generator.generate(0);
    FAIL() << "expected ShardBudgetError";
  } catch (const ShardBudgetError& e) {
    EXPECT_NE(std::string(e.what()).find("push shard 0"), std::string::npos) << e.what();
  }
}

TEST(ShardGenerator, WrittenShardReadsBackIdentically) {
  ShardGenerator generator(tiny("pull", 5));
  const GeneratedShard shard = generator.generate(2);
  const auto dir = std::filesystem::temp_directory_path() / ("stap_data_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir / "pull");
  const std::string stem = nn::dataset_shard_stem(dir.string(), "pull", 2);
  nn::write_dataset_shard(stem, shard.info, shard.samples);
  const nn::DatasetShard back = nn::read_dataset_shard(stem, "pull");
  EXPECT_EQ(back.samples, shard.samples);
  EXPECT_EQ(back.info.calls, shard.info.calls);
  EXPECT_THROW(nn::read_dataset_shard(stem, "push"), std::exception);
  std::filesystem::remove_all(dir);
}

TEST(ShardGenerator, BadConfigIsRefused) {
  DatasetGeneratorConfig c = tiny("wave");
  EXPECT_THROW(ShardGenerator{c}, ConfigError);
  c = tiny("pick", 0);
  EXPECT_THROW(ShardGenerator{c}, ConfigError);
  c = tiny("place");
  c.min_boxes_on_rack = 5;
  EXPECT_THROW(ShardGenerator{c}, ConfigError);
}

TEST(ShardGenerator, ActorProposedActionsLieAroundTheActorsAction) {
  DatasetGeneratorConfig c = tiny("place", 10);
  c.action_library = std::string(STAP_SOURCE_MODELS_DIR) + "/dataset";
  c.action_policy_noise = 0.0;  // the actor's own actions
  const nlohmann::ordered_json manifest = generator_manifest(c);
  EXPECT_EQ(manifest.at("action_library"), c.action_library);
  EXPECT_EQ(manifest.at("action_library_weights").get<std::string>().size(), 16u);
  ShardGenerator deterministic(c);
  const GeneratedShard exact = deterministic.generate(0);
  c.action_policy_noise = 0.3;
  ShardGenerator noisy(c);
  const GeneratedShard around = noisy.generate(0);
  ShardGenerator sampler(tiny("place", 10));
  const GeneratedShard sampled = sampler.generate(0);
  ASSERT_EQ(exact.samples.size(), 10u);
  ASSERT_EQ(around.samples.size(), 10u);
  // Same executions (the same seeds draw the same calls and scenes) until balancing drops a failure; compare the
  // first sample, kept in all three.
  const auto& a0 = exact.samples[0].transition;
  const auto& n0 = around.samples[0].transition;
  const auto& s0 = sampled.samples[0].transition;
  EXPECT_EQ(exact.samples[0].scene_seed, around.samples[0].scene_seed);
  EXPECT_NE(a0.action, s0.action);
  double distance = 0.0;
  for (int i = 0; i < 4; ++i) distance += std::abs(a0.action[i] - n0.action[i]);
  EXPECT_GT(distance, 0.0);
  EXPECT_LT(distance, 4 * 1.5);  // within a few sigma of the actor's action
  c.action_library = "/nonexistent";
  EXPECT_THROW(generator_manifest(c), nn::FileFormatError);
}

TEST(ShardGenerator, CrowdedRackShardDrawsOnlyCrowdedStatesAndSaysSo) {
  DatasetGeneratorConfig c = tiny("place", 8);
  EXPECT_FALSE(generator_manifest(c).contains("min_boxes_on_rack"));  // older shards' manifests still match
  c.min_boxes_on_rack = 3;
  EXPECT_EQ(generator_manifest(c).at("min_boxes_on_rack"), 3);
  ShardGenerator generator(c);
  const GeneratedShard shard = generator.generate(0);
  ASSERT_EQ(shard.samples.size(), 8u);
  const CallTable table = make_call_table(sim::Skill::kPlace);
  for (const auto& [call, stats] : shard.calls) {
    EXPECT_GE(table.states[table.calls.at(call).state].boxes_on_rack(), 3) << table.calls.at(call).action.to_string();
  }
}

}  // namespace
}  // namespace stap::data
