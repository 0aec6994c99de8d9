#include "stap_planning/objective.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace stap::planning {
namespace {

nn::RolloutResult two_step_rollout() {
  nn::RolloutResult r;
  r.q_mean.resize(2, 4);
  r.q_std.resize(2, 4);
  r.q_mean << 0.9f, 0.5f, 0.8f, 0.1f,  //
      0.9f, 0.9f, 0.2f, 0.9f;
  r.q_std << 0.0f, 0.3f, 0.1f, 0.0f,  //
      0.4f, 0.0f, 0.0f, 0.0f;
  r.log_success.resize(4);
  for (int b = 0; b < 4; ++b) r.log_success[b] = std::log(r.q_mean(0, b)) + std::log(r.q_mean(1, b));
  return r;
}

TEST(Objective, ProductIsTheLogSuccess) {
  std::vector<double> scores;
  std::vector<int> scratch;
  const nn::RolloutResult r = two_step_rollout();
  score_rollout({}, r, 2, 4, scores, scratch);
  for (int b = 0; b < 4; ++b) EXPECT_FLOAT_EQ(scores[b], r.log_success[b]);
}

TEST(Objective, LowerConfidenceBoundSubtractsTheStd) {
  ObjectiveConfig config;
  config.kind = "lcb";
  config.lcb_alpha = 1.0;
  std::vector<double> scores;
  std::vector<int> scratch;
  score_rollout(config, two_step_rollout(), 2, 4, scores, scratch);
  EXPECT_NEAR(scores[0], std::log(0.9) + std::log(0.5), 1e-6);
  EXPECT_NEAR(scores[1], std::log(0.2) + std::log(0.9), 1e-6);
  EXPECT_NEAR(scores[3], std::log(0.1) + std::log(0.9), 1e-6);
}

TEST(Objective, ScodFilterRemovesTheMostUncertainSamplesOfEveryStep) {
  ObjectiveConfig config;
  config.uncertainty_filter_per_step = 1;
  std::vector<double> scores;
  std::vector<int> scratch;
  score_rollout(config, two_step_rollout(), 2, 4, scores, scratch);
  EXPECT_EQ(scores[0], kRemovedScore);  // largest std at step 1
  EXPECT_EQ(scores[1], kRemovedScore);  // largest std at step 0
  EXPECT_GT(scores[2], kRemovedScore);
  EXPECT_GT(scores[3], kRemovedScore);
  EXPECT_TRUE(config.needs_uncertainty());
  EXPECT_FALSE(ObjectiveConfig{}.needs_uncertainty());
}

}  // namespace
}  // namespace stap::planning
