#include "stap_data/dataset_environment.hpp"

#include <gtest/gtest.h>

#include "stap_core/errors.hpp"

namespace stap::data {
namespace {

DatasetGeneratorConfig config_of(const std::string& primitive) {
  DatasetGeneratorConfig c;
  c.primitive = primitive;
  return c;
}

TEST(DatasetSkillEnvironment, AnEpisodeIsDeterministicForItsSeed) {
  DatasetSkillEnvironment a(config_of("place")), b(config_of("place"));
  for (std::uint64_t seed : {1ull, 77ull, 123456789ull}) {
    const SkillObservation x = a.reset(seed), y = b.reset(seed);
    EXPECT_EQ(a.call(), b.call());
    EXPECT_EQ(x.policy_state, y.policy_state);
    EXPECT_EQ(x.dynamics_state, y.dynamics_state);
    EXPECT_EQ(a.sample_heuristic_action(), b.sample_heuristic_action());
  }
}

TEST(DatasetSkillEnvironment, DrawsItsCallsAndScenesAsTheDatasetDoes) {
  DatasetSkillEnvironment environment(config_of("pick"));
  DatasetGeneratorConfig c = config_of("pick");
  DatasetScenes scenes(sim::Skill::kPick, c.scene, c.simulator_preset, c.scene_retries);
  for (std::uint64_t seed = 10; seed < 15; ++seed) {
    const SkillObservation obs = environment.reset(seed);
    ASSERT_EQ(environment.call(), scenes.draw_call(seed));
    const auto scene = scenes.scene(environment.call(), seed);
    ASSERT_TRUE(scene.has_value());
    EXPECT_EQ(environment.scene().snapshot.objects.size(), scene->scene.snapshot.objects.size());
    EXPECT_EQ(obs.num_object_rows, static_cast<int>(scene->scene.snapshot.objects.size()));
    EXPECT_EQ(environment.arguments(), environment.call_table().calls[environment.call()].action.args);
  }
}

TEST(DatasetSkillEnvironment, HeuristicActionsSucceedOnSomeEpisodesAndFailWithAReason) {
  DatasetSkillEnvironment environment(config_of("pick"));
  int successes = 0, failures_with_reason = 0;
  for (std::uint64_t seed = 0; seed < 30; ++seed) {
    environment.reset(seed);
    const SkillStepResult r = environment.step(environment.sample_heuristic_action());
    if (r.reward > 0.5f) {
      ++successes;
      EXPECT_TRUE(r.failure.empty());
    } else if (!r.failure.empty()) {
      ++failures_with_reason;
    }
  }
  EXPECT_GT(successes, 0);
  EXPECT_EQ(successes + failures_with_reason, 30);
}

TEST(DatasetSkillEnvironment, RefusesSteppingWithoutAnEpisodeAndBadActions) {
  DatasetSkillEnvironment environment(config_of("push"));
  EXPECT_THROW(environment.step(ActionVector::Zero()), FailedPreconditionError);
  EXPECT_THROW(environment.scene(), FailedPreconditionError);
  environment.reset(3);
  ActionVector bad = ActionVector::Zero();
  bad[2] = 1.5f;
  EXPECT_THROW(environment.step(bad), InvalidArgumentError);
  environment.step(ActionVector::Zero());
  EXPECT_THROW(environment.step(ActionVector::Zero()), FailedPreconditionError);  // the episode has ended
}

}  // namespace
}  // namespace stap::data
