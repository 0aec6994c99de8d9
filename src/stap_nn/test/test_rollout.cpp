// The batched rollout equals the step-by-step reference computation (given plans and the policy rollout,
// with and without shuffled policy orders, several chunks on two threads), returns the right top k, rejects
// bad skeletons, and allocates nothing per sample.

#include <gtest/gtest.h>

#include "rollout_fixture.hpp"
#include "stap_nn/ensemble.hpp"
#include "stap_core/errors.hpp"
// Last: it defines malloc & co., after every header that declares them.
#include "malloc_counter.hpp"

namespace stap::nn {
namespace {

constexpr int kObjects = 5;

struct Scene {
  Rng rng{7};
  std::unique_ptr<test::RandomSkill> pick = test::random_skill("pick", 32, rng);
  std::unique_ptr<test::RandomSkill> place = test::random_skill("place", 48, rng, 3);
  RolloutProblem problem;
  Scene() {
    problem.initial_state = test::random_state(rng, kObjects);
    problem.num_object_rows = kObjects;
    problem.steps = {{&pick->skill, {3}}, {&place->skill, {3, 1}}, {&pick->skill, {2}}, {&place->skill, {2, 5}}};
  }
};

void expect_equal(const RolloutResult& a, const RolloutResult& b, bool compare_actions) {
  ASSERT_EQ(a.log_success.size(), b.log_success.size());
  EXPECT_LT((a.log_success - b.log_success).cwiseAbs().maxCoeff(), 2e-4f);
  EXPECT_LT((a.q_mean - b.q_mean).cwiseAbs().maxCoeff(), 2e-5f);
  if (compare_actions) {
    EXPECT_LT((a.actions - b.actions).cwiseAbs().maxCoeff(), 2e-5f);
  }
}

TEST(BatchedRollout, EqualsStepByStepReference) {
  Scene s;
  const Eigen::Index batch = 300;
  const std::vector<float> actions = test::random_actions(s.rng, 4 * batch);
  ThreadPool pool(2);
  BatchedRollout rollout(&pool);
  rollout.set_chunk_rows(64);
  RolloutOptions options;
  options.top_k = 3;
  RolloutResult fast, slow;
  rollout.run(s.problem, batch, actions.data(), options, fast);
  reference_rollout(s.problem, batch, actions.data(), slow);
  expect_equal(fast, slow, false);
  EXPECT_GT(fast.q_mean.maxCoeff() - fast.q_mean.minCoeff(), 0.1f) << "Q should vary across samples";

  // Top k: the best log success, and the predicted states of that sample step by step.
  Eigen::Index best = 0;
  fast.log_success.maxCoeff(&best);
  ASSERT_EQ(fast.best.size(), 3u);
  EXPECT_EQ(fast.best[0], best);
  EXPECT_GE(fast.log_success(fast.best[1]), fast.log_success(fast.best[2]));
  EXPECT_TRUE(fast.best_states.row(0).isApprox(s.problem.initial_state));
  RolloutProblem one = s.problem;
  RolloutResult single;
  RolloutOptions top1;
  for (int t = 0; t < 4; ++t) {
    one.steps.assign(s.problem.steps.begin(), s.problem.steps.begin() + t + 1);
    std::vector<float> a;
    for (int u = 0; u <= t; ++u) a.insert(a.end(), &actions[(u * batch + best) * 4], &actions[(u * batch + best) * 4 + 4]);
    rollout.run(one, 1, a.data(), top1, single);
    EXPECT_LT((single.best_states.row(t + 1) - fast.best_states.row(t + 1)).cwiseAbs().maxCoeff(), 1e-5f);
  }
}

TEST(BatchedRollout, PolicyRolloutAndShuffleMatchReference) {
  Scene s;
  ThreadPool pool(2);
  BatchedRollout rollout(&pool);
  rollout.set_chunk_rows(16);
  RolloutResult fast, slow;
  std::mt19937_64 shuffle_a(3), shuffle_b(3);
  s.problem.shuffle_rng = &shuffle_a;
  rollout.run(s.problem, 40, nullptr, {}, fast);
  s.problem.shuffle_rng = &shuffle_b;
  reference_rollout(s.problem, 40, nullptr, slow);
  expect_equal(fast, slow, true);
  // All samples start alike and follow the same deterministic policy.
  EXPECT_LT(fast.log_success.maxCoeff() - fast.log_success.minCoeff(), 1e-5f);
}

TEST(BatchedRollout, PlainModeUpdatesEveryFeature) {
  Scene s;
  s.problem.keep_static_features = false;
  s.problem.num_object_rows = 7;
  s.problem.initial_state = test::random_state(s.rng, 7);
  const std::vector<float> actions = test::random_actions(s.rng, 4 * 50);
  BatchedRollout rollout;
  RolloutResult fast, slow;
  RolloutOptions options;
  options.top_k = 1;
  rollout.run(s.problem, 50, actions.data(), options, fast);
  reference_rollout(s.problem, 50, actions.data(), slow);
  expect_equal(fast, slow, false);
  EXPECT_NE(fast.best_states(1, feature::kFirstStatic), s.problem.initial_state(feature::kFirstStatic)) << "static features change";
}

TEST(BatchedRollout, ReusesOneEngineAcrossProblemsAndFillsUncertainty) {
  Scene s;
  Rng rng(9);
  auto wide = test::random_skill("wide", 96, rng);
  // An ensemble of the small skills' critics plus one more stands in for a trained one.
  auto extra = test::random_skill("extra", 32, rng);
  QEnsemble ensemble({s.pick->skill.critics[0], s.pick->skill.critics[1], extra->skill.critics[0]});
  wide->skill.uncertainty = &ensemble;
  ThreadPool pool(2);
  BatchedRollout rollout(&pool);
  rollout.set_chunk_rows(32);
  const std::vector<float> actions = test::random_actions(s.rng, 4 * 100);
  RolloutResult fast, slow;
  rollout.run(s.problem, 100, actions.data(), {}, fast);  // small networks first, then wider ones
  s.problem.steps[2].skill = &wide->skill;
  rollout.run(s.problem, 100, actions.data(), {}, fast);
  reference_rollout(s.problem, 100, actions.data(), slow);
  EXPECT_LT((fast.log_success - slow.log_success).cwiseAbs().maxCoeff(), 2e-4f);
  // Step 2 has the ensemble: its mean and std are the members' on the policy-ordered inputs.
  EXPECT_GT(fast.q_std.row(2).minCoeff(), 0.0f);
  EXPECT_EQ(fast.q_std.row(0).maxCoeff(), 0.0f);
  RolloutOptions no_std;
  no_std.compute_uncertainty = false;
  rollout.run(s.problem, 100, actions.data(), no_std, fast);
  EXPECT_EQ(fast.q_std.row(2).maxCoeff(), 0.0f);
}

TEST(BatchedRollout, RejectsBadSkeletons) {
  Scene s;
  BatchedRollout rollout;
  RolloutResult r;
  const std::vector<float> actions = test::random_actions(s.rng, 4 * 4);
  RolloutProblem bad = s.problem;
  bad.steps[1].argument_rows = {9};
  EXPECT_THROW(rollout.run(bad, 1, actions.data(), {}, r), InvalidArgumentError);
  bad = s.problem;
  bad.steps.clear();
  EXPECT_THROW(rollout.run(bad, 1, actions.data(), {}, r), InvalidArgumentError);
  RolloutSkill no_dynamics = s.pick->skill;
  no_dynamics.dynamics = nullptr;
  bad = s.problem;
  bad.steps[0].skill = &no_dynamics;
  EXPECT_THROW(rollout.run(bad, 1, actions.data(), {}, r), InvalidArgumentError);
  RolloutSkill no_actor = s.pick->skill;
  no_actor.actor = nullptr;
  bad.steps[0].skill = &no_actor;
  EXPECT_THROW(rollout.run(bad, 1, nullptr, {}, r), InvalidArgumentError);
  RolloutOptions options;
  options.top_k = 2;
  EXPECT_THROW(rollout.run(s.problem, 1, actions.data(), options, r), InvalidArgumentError);
}

TEST(BatchedRollout, AllocatesNothingPerSample) {
  Scene s;
  ThreadPool pool(2);
  BatchedRollout rollout(&pool);
  rollout.set_chunk_rows(64);
  const std::vector<float> actions = test::random_actions(s.rng, 4 * 2000);
  RolloutOptions options;
  options.top_k = 5;
  RolloutResult r;
  rollout.reserve(s.problem, 2000, options);
  auto count = [&](Eigen::Index batch, const float* plans) {
    rollout.run(s.problem, batch, plans, options, r);  // sizes the result for this batch and mode
    const long before = stap_test::allocations();
    rollout.run(s.problem, batch, plans, options, r);
    return stap_test::allocations() - before;
  };
  // Only the per-call row orders of each step allocate: a constant, whatever the batch.
  const long small = count(100, actions.data());
  EXPECT_EQ(count(2000, actions.data()), small);
  EXPECT_LE(small, 6 * 4);
  EXPECT_EQ(count(2000, nullptr), count(100, nullptr));
}

}  // namespace
}  // namespace stap::nn
