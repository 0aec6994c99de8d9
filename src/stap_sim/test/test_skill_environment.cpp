// The simulator-backed SkillEnvironment: episodes replay from their seed, the states have the documented
// layout, the heuristic actions succeed on the training distributions about as often as the heuristics do,
// and bad calls are refused.

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "stap_core/errors.hpp"
#include "stap_sim/skill_environment.hpp"

namespace stap::sim {
namespace {

SkillEnvironmentConfig config_for(const std::string& skill) {
  SkillEnvironmentConfig c;
  c.skill = skill;
  return c;
}

TEST(SimulatedSkillEnvironment, SameSeedReplaysTheSameEpisode) {
  SimulatedSkillEnvironment env(config_for("pick"));
  EXPECT_EQ(env.info().skill, "pick");
  EXPECT_EQ(env.info().simulator_preset, "head");
  EXPECT_EQ(env.info().state_layout, kStateLayoutId);

  const SkillObservation a = env.reset(42);
  const ActionVector action_a = env.sample_heuristic_action();
  const SkillStepResult step_a = env.step(action_a);
  const std::vector<std::string> args_a = env.arguments();

  env.reset(7);  // another episode in between must not leak into the replay
  env.step(env.sample_heuristic_action());

  const SkillObservation b = env.reset(42);
  const ActionVector action_b = env.sample_heuristic_action();
  const SkillStepResult step_b = env.step(action_b);
  EXPECT_EQ(env.arguments(), args_a);
  EXPECT_TRUE(a.policy_state == b.policy_state);
  EXPECT_TRUE(a.dynamics_state == b.dynamics_state);
  EXPECT_EQ(a.num_object_rows, b.num_object_rows);
  EXPECT_TRUE(action_a == action_b);
  EXPECT_EQ(step_a.reward, step_b.reward);
  EXPECT_TRUE(step_a.next_dynamics_state == step_b.next_dynamics_state);
}

TEST(SimulatedSkillEnvironment, StatesFollowTheLayout) {
  SimulatedSkillEnvironment env(config_for("pull"));
  for (std::uint64_t seed = 0; seed < 3; ++seed) {
    const SkillObservation obs = env.reset(seed);
    ASSERT_EQ(obs.num_argument_rows, 2);  // pull(box, hook)
    const GeneratedScene& scene = env.scene();
    EXPECT_EQ(obs.num_object_rows, static_cast<int>(scene.objects.size()));
    EXPECT_EQ(scene.snapshot.held_object, env.arguments()[1]) << "the hook starts in hand";
    // EE and the argument rows are identical in both orders; empty rows are zero.
    EXPECT_TRUE(obs.policy_state.head(12 * 3) == obs.dynamics_state.head(12 * 3));
    for (int row = obs.num_object_rows + 1; row < kMaxObjects; ++row) {
      EXPECT_TRUE(obs.policy_state.segment(12 * row, 12).isZero()) << "row " << row;
    }
    // The policy state permutes only the other objects' rows: the same multiset of rows.
    float sum_policy = obs.policy_state.sum(), sum_dynamics = obs.dynamics_state.sum();
    EXPECT_NEAR(sum_policy, sum_dynamics, 1e-4);
  }
}

TEST(SimulatedSkillEnvironment, RefusesBadCalls) {
  SimulatedSkillEnvironment env(config_for("pick"));
  EXPECT_THROW(env.sample_heuristic_action(), FailedPreconditionError);
  EXPECT_THROW(env.step(ActionVector::Zero()), FailedPreconditionError);
  env.reset(1);
  ActionVector bad = ActionVector::Zero();
  bad[2] = 1.5f;
  EXPECT_THROW(env.step(bad), InvalidArgumentError);
  env.step(ActionVector::Zero());
  EXPECT_THROW(env.step(ActionVector::Zero()), FailedPreconditionError) << "one step per episode";

  SkillEnvironmentConfig wrong = config_for("place");
  wrong.task = "train_pick";
  EXPECT_THROW(SimulatedSkillEnvironment{wrong}, ConfigError);
  SkillEnvironmentConfig unknown = config_for("fly");
  EXPECT_THROW(SimulatedSkillEnvironment{unknown}, ConfigError);
}

// The reference sampler's heuristic part (no noise, no uniform actions) on each training distribution.
// Measured on 300 episodes (seeds 1000..1299; STAP_TEST_EPISODES=300 STAP_TEST_VERBOSE=1 prints the
// failures): pick 0.41 (37 % of the scenes put the box outside the workspace), place 0.44, pull 0.15,
// push 0.07. The bounds are about 2.5 standard errors of 100 episodes around those rates, so the test
// catches a broken heuristic, success rule or environment, not sampling noise.
struct RateCase {
  const char* skill;
  double floor;
  double ceiling;
};

class HeuristicRates : public ::testing::TestWithParam<RateCase> {};

TEST_P(HeuristicRates, HeuristicActionsSucceed) {
  SkillEnvironmentConfig c = config_for(GetParam().skill);
  c.heuristic_probability = 1.0;
  c.heuristic_noise = 0.0;
  SimulatedSkillEnvironment env(c);
  const char* override_episodes = std::getenv("STAP_TEST_EPISODES");  // for measuring the rates
  const int episodes = override_episodes != nullptr ? std::atoi(override_episodes) : 100;
  int successes = 0;
  for (int e = 0; e < episodes; ++e) {
    env.reset(1000 + static_cast<std::uint64_t>(e));
    const SkillStepResult r = env.step(env.sample_heuristic_action());
    successes += r.reward > 0.5f ? 1 : 0;
    if (std::getenv("STAP_TEST_VERBOSE") != nullptr && r.reward < 0.5f) {
      std::printf("  seed %d %s: %s\n", 1000 + e, env.scene().skeleton[0].to_string().c_str(), r.failure.c_str());
    }
  }
  const double rate = static_cast<double>(successes) / episodes;
  const SkillEnvironmentTiming& t = env.timing();
  std::printf("%s: heuristic success %.3f over %d episodes; %.1f ms/reset, %.1f ms/step\n", GetParam().skill, rate,
              episodes, 1e3 * t.reset_seconds / t.resets, 1e3 * t.step_seconds / t.steps);
  EXPECT_GE(rate, GetParam().floor);
  EXPECT_LE(rate, GetParam().ceiling);
}

INSTANTIATE_TEST_SUITE_P(TrainingDistributions, HeuristicRates,
                         ::testing::Values(RateCase{"pick", 0.28, 0.55}, RateCase{"place", 0.30, 0.58},
                                           RateCase{"pull", 0.06, 0.26}, RateCase{"push", 0.02, 0.15}),
                         [](const auto& info) { return std::string(info.param.skill); });

}  // namespace
}  // namespace stap::sim
