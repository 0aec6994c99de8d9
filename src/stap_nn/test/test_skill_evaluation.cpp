// The held-out figures of a skill: ECE and AUROC against hand-computed and brute-force values, and
// evaluate_skill's episode accounting and determinism.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "stap_core/errors.hpp"
#include "stap_nn/skill_evaluation.hpp"
#include "stap_nn/toy_environment.hpp"

namespace stap::nn {
namespace {

TEST(Calibration, ExpectedCalibrationErrorByHand) {
  // Bin [0.2, 0.3): Q 0.25 ×4, outcomes 1 of 4 → |0.25 − 0.25| = 0. Bin [0.9, 1]: Q 0.9, 1.0, outcomes 0, 1 →
  // |0.95 − 0.5| = 0.45, weight 2/6.
  const std::vector<double> q{0.25, 0.25, 0.25, 0.25, 0.9, 1.0};
  const std::vector<double> y{1, 0, 0, 0, 0, 1};
  EXPECT_NEAR(expected_calibration_error(q, y, 10), 0.45 * 2 / 6, 1e-12);
  // One bin: |mean q − mean y|.
  EXPECT_NEAR(expected_calibration_error(q, y, 1), std::fabs((4 * 0.25 + 0.9 + 1.0) / 6 - 2.0 / 6), 1e-12);
  EXPECT_THROW(expected_calibration_error({1.5}, {1}, 10), InvalidArgumentError);
  EXPECT_THROW(expected_calibration_error({0.5}, {1, 0}, 10), InvalidArgumentError);
}

TEST(Calibration, AurocMatchesPairCounting) {
  EXPECT_DOUBLE_EQ(auroc({0.1, 0.2, 0.8, 0.9}, {0, 0, 1, 1}), 1.0);
  EXPECT_DOUBLE_EQ(auroc({0.9, 0.8, 0.2, 0.1}, {0, 0, 1, 1}), 0.0);
  EXPECT_DOUBLE_EQ(auroc({0.5, 0.5, 0.5}, {0, 1, 1}), 0.5);
  EXPECT_TRUE(std::isnan(auroc({0.1, 0.2}, {1, 1})));
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<int> level(0, 9);  // coarse values: many ties
  std::bernoulli_distribution coin(0.4);
  std::vector<double> q(300), y(300);
  for (std::size_t i = 0; i < q.size(); ++i) {
    y[i] = coin(rng) ? 1 : 0;
    q[i] = std::min(9, level(rng) + static_cast<int>(3 * y[i])) / 9.0;
  }
  double wins = 0, pairs = 0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    for (std::size_t j = 0; j < q.size(); ++j) {
      if (y[i] == 1 && y[j] == 0) {
        pairs += 1;
        wins += q[i] > q[j] ? 1.0 : (q[i] == q[j] ? 0.5 : 0.0);
      }
    }
  }
  EXPECT_NEAR(auroc(q, y), wins / pairs, 1e-12);
  const CalibrationMetrics m = calibration_metrics(q, y, 10);
  EXPECT_EQ(m.samples, 300);
  EXPECT_NEAR(m.auroc, wins / pairs, 1e-12);
}

TEST(SkillEvaluation, CountsEpisodesAndIsDeterministic) {
  SacConfig c;
  c.actor_hidden_sizes = {16};
  c.critic_hidden_sizes = {16};
  SacAgent agent(c, 4);
  ToyBanditEnvironment env;
  SkillEvaluationConfig e;
  e.episodes = 50;
  const SkillEvaluation a = evaluate_skill(agent, env, e, 9);
  const SkillEvaluation b = evaluate_skill(agent, env, e, 9);
  EXPECT_EQ(a.deterministic.samples, 50);
  EXPECT_EQ(a.planner_like.samples, 50);
  EXPECT_EQ(a.success_rate, b.success_rate);
  EXPECT_EQ(a.planner_like.mean_q, b.planner_like.mean_q);
  EXPECT_EQ(a.planner_like.success_rate, b.planner_like.success_rate);
  // Without noise the planner-like actions are the deterministic ones.
  e.planner_noise = 0;
  const SkillEvaluation quiet = evaluate_skill(agent, env, e, 9);
  EXPECT_EQ(quiet.planner_like.success_rate, quiet.success_rate);
  EXPECT_EQ(quiet.planner_like.mean_q, quiet.deterministic.mean_q);
  int failed = 0;
  for (const auto& [reason, count] : a.failures) failed += count;
  EXPECT_EQ(failed, static_cast<int>(std::lround((1 - a.success_rate) * 50))) << "every failure has a reason";
  const Json j = a.to_json();
  EXPECT_EQ(j.at("planner_like").at("samples").get<std::int64_t>(), 50);
}

}  // namespace
}  // namespace stap::nn
