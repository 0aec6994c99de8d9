// Every planner on the paper's Fig. 2 toy (toy_models.hpp): place then push, product of two Q-functions.

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>

#include "stap_planning/planner_presets.hpp"
#include "stap_planning/sampling_planners.hpp"
#include "toy_models.hpp"

namespace stap::planning {
namespace {

using test::kToyOptimum;
using test::toy_problem;
using test::ToyModels;

void expect_optimum(const PlanResult& r, double tolerance) {
  ASSERT_TRUE(r.has_plan());
  EXPECT_NEAR(r.actions(0, 0), kToyOptimum, tolerance);
  EXPECT_NEAR(r.actions(1, 0), -kToyOptimum, tolerance);
  EXPECT_GT(r.predicted_success, 0.45);
  EXPECT_LE(r.predicted_success, 0.51);
  ASSERT_EQ(r.q_mean.size(), 2u);
  EXPECT_NEAR(r.q_mean[0] * r.q_mean[1], r.predicted_success, 1e-4);
  EXPECT_EQ(r.predicted_states.size(), 3u);
}

TEST(SamplingPlanners, EveryMethodReachesTheToyOptimum) {
  ToyModels models;
  PlannerPreset preset;
  for (const std::string method : {"random_shooting", "policy_shooting", "random_cem", "policy_cem"}) {
    SCOPED_TRACE(method);
    std::unique_ptr<Planner> planner = make_planner(method, preset, models);
    const PlanResult r = planner->plan(toy_problem(), {}, 7);
    EXPECT_EQ(r.status, PlanStatus::kSolved);
    // Shooting samples 8-D uniformly (only 2 dimensions matter): its tolerance is wider.
    expect_optimum(r, method.find("shooting") != std::string::npos ? 0.1 : 0.02);
  }
}

TEST(SamplingPlanners, GreedyIsThePolicyAndMissesTheOptimum) {
  ToyModels models;
  GreedyPlanner greedy(models);
  const PlanResult r = greedy.plan(toy_problem(), {}, 0);
  ASSERT_TRUE(r.has_plan());
  EXPECT_EQ(r.actions(0, 0), 0.0f);  // the policy: x = 0, then a = −x
  EXPECT_EQ(r.actions(1, 0), 0.0f);
  EXPECT_LT(r.predicted_success, 1e-6);
  EXPECT_EQ(r.samples, 1);
}

TEST(SamplingPlanners, CemEliteMeanObjectiveRisesAcrossIterations) {
  ToyModels models;
  CemConfig config;
  config.init = "random";
  config.initial_sigma = 1.0;
  config.samples = 100;  // small enough that the first elites are still poor
  std::vector<double> elite_means;
  CemPlanner planner("random_cem", models, config);
  planner.plan(toy_problem(), {}, 3, [&](const PlanProgress& p) { elite_means.push_back(p.elite_mean_log_objective); });
  ASSERT_EQ(elite_means.size(), 10u);
  for (std::size_t i = 1; i < elite_means.size(); ++i) EXPECT_GE(elite_means[i], elite_means[i - 1] - 1e-9) << i;
  EXPECT_GT(elite_means.back(), elite_means.front() + 0.1);
  EXPECT_NEAR(elite_means.back(), std::log(0.5), 0.05);  // the elites converge on the optimum
}

TEST(SamplingPlanners, SameSeedSamePlan) {
  ToyModels models;
  PlannerPreset preset;
  auto a = make_planner("policy_cem", preset, models)->plan(toy_problem(), {}, 11);
  auto b = make_planner("policy_cem", preset, models)->plan(toy_problem(), {}, 11);
  auto c = make_planner("policy_cem", preset, models)->plan(toy_problem(), {}, 12);
  EXPECT_EQ(a.actions, b.actions);
  EXPECT_NE(a.actions, c.actions);
}

TEST(SamplingPlanners, LowerConfidenceBoundStopsShortOfTheUncertainOptimum) {
  ToyModels models;  // std = 2·max(0, x − 0.5): the optimum x* ≈ 0.577 is uncertain
  PlannerPreset preset;
  const PlanResult product = make_planner("policy_cem", preset, models)->plan(toy_problem(), {}, 5);
  const PlanResult lcb = make_planner("lcb_policy_cem", preset, models)->plan(toy_problem(), {}, 5);
  ASSERT_TRUE(lcb.has_plan());
  EXPECT_LT(lcb.actions(0, 0), product.actions(0, 0) - 0.02);
  EXPECT_LE(lcb.actions(0, 0), 0.56);
}

TEST(SamplingPlanners, UncertaintyFilterCemNeverReturnsAFilteredSample) {
  ToyModels models;
  PlannerPreset preset;
  preset.ensemble_policy_cem.objective.uncertainty_filter_per_step = 400;  // 40 % of every population
  preset.scod_policy_cem.objective.uncertainty_filter_per_step = 400;
  for (const char* method : {"ensemble_policy_cem", "scod_policy_cem"}) {
    const PlanResult r = make_planner(method, preset, models)->plan(toy_problem(), {}, 5);
    ASSERT_TRUE(r.has_plan()) << method;
    EXPECT_LT(r.actions(0, 0), kToyOptimum) << method;  // the most uncertain samples (largest x) never win
    EXPECT_GT(r.predicted_success, 0.1) << method;
  }
}

TEST(SamplingPlanners, SampleBudgetAndTimeLimitStopEarlyWithTheBestPlanSoFar) {
  ToyModels models(100);  // chunks of 100: the termination is polled between chunks
  CemConfig config;
  config.samples = 1000;
  CemPlanner planner("policy_cem", models, config);
  PlanningTermination budget;
  EXPECT_FALSE(budget.has_sample_budget());
  budget.sample_budget(1500);
  EXPECT_TRUE(budget.has_sample_budget());
  EXPECT_EQ(budget.sample_budget(), 1500);
  const PlanResult r = planner.plan(toy_problem(), budget, 1);
  EXPECT_EQ(r.status, PlanStatus::kTimeLimit);
  EXPECT_TRUE(r.has_plan());
  EXPECT_GE(r.samples, 1500);
  EXPECT_LT(r.samples, 1600);

  ShootingConfig shooting;
  shooting.samples = 100000000;
  ShootingPlanner slow("random_shooting", models, shooting);
  PlanningTermination time;
  time.time_limit(0.05);
  const PlanResult t = slow.plan(toy_problem(), time, 1);
  EXPECT_EQ(t.status, PlanStatus::kTimeLimit);
  EXPECT_TRUE(t.has_plan());
  EXPECT_LT(t.samples, 100000000);
}

TEST(SamplingPlanners, CancelFlagStopsThePlan) {
  ToyModels models(100);
  std::atomic<bool> cancel{false};
  PlanningTermination termination;
  termination.cancel_flag(&cancel);
  CemPlanner planner("policy_cem", models, CemConfig{});
  const PlanResult r = planner.plan(toy_problem(), termination, 1, [&](const PlanProgress& p) {
    if (p.iteration == 2) cancel = true;
  });
  EXPECT_EQ(r.status, PlanStatus::kCancelled);
  EXPECT_EQ(r.iterations, 2);
  EXPECT_TRUE(r.has_plan());
}

TEST(SamplingPlanners, BadConfigurationsAreRefused) {
  ToyModels models;
  CemConfig config;
  config.samples = 10;
  config.elites = 10;
  EXPECT_THROW(CemPlanner("cem", models, config), InvalidArgumentError);
  EXPECT_THROW(CemPlanner("cem", models, CemConfig{}).plan(PlanningProblem{}, {}, 0), InvalidArgumentError);
  EXPECT_THROW(PlanningTermination().time_limit(0.0), InvalidArgumentError);
  EXPECT_THROW(PlanningTermination().sample_budget(0), InvalidArgumentError);
}

TEST(PlanStatus, Names) {
  EXPECT_STREQ(asString(PlanStatus::kSolved), "solved");
  EXPECT_STREQ(asString(PlanStatus::kTimeLimit), "time_limit");
  EXPECT_STREQ(asString(PlanStatus::kCancelled), "cancelled");
  EXPECT_STREQ(asString(PlanStatus::kFailed), "failed");
}

}  // namespace
}  // namespace stap::planning
