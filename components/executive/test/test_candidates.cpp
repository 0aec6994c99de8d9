// Choosing among candidate skeletons: the highest predicted success wins, SCOD policy CEM breaks ties by lower
// uncertainty and the others by order, candidates without a plan never win, greedy plans only the first; the
// winner's first plan is reused once.

#include <gtest/gtest.h>

#include "executive/candidates.hpp"

namespace executive {
namespace {

TEST(Candidates, HighestPredictedSuccessWinsAndTiesFollowTheMethod) {
  EXPECT_EQ(choose_candidate({}, false), -1);
  EXPECT_EQ(choose_candidate({{false, 0.9, 0.0}}, false), -1);
  EXPECT_EQ(choose_candidate({{true, 0.2, 0.0}, {true, 0.7, 0.5}, {false, 0.9, 0.0}}, false), 1);
  const std::vector<CandidateScore> tie{{true, 0.5, 0.3}, {true, 0.5, 0.1}, {true, 0.4, 0.0}};
  EXPECT_EQ(choose_candidate(tie, false), 0);
  EXPECT_EQ(choose_candidate(tie, true), 1);
  // Lexicographic: success first, uncertainty only among equals.
  EXPECT_EQ(choose_candidate({{true, 0.6, 0.9}, {true, 0.5, 0.0}}, true), 0);
  EXPECT_TRUE(breaks_ties_by_uncertainty("scod_policy_cem"));
  EXPECT_TRUE(breaks_ties_by_uncertainty("ensemble_policy_cem"));
  EXPECT_FALSE(breaks_ties_by_uncertainty("policy_cem"));
  EXPECT_FALSE(plans_every_candidate("greedy"));
  EXPECT_TRUE(plans_every_candidate("policy_cem"));
}

struct CountingPlanner : stap::planning::Planner {
  int calls = 0;
  std::string name() const override { return "counting"; }
  stap::planning::PlanResult plan(const stap::planning::PlanningProblem&, const stap::planning::PlanningTermination&,
                                  std::uint64_t, const stap::planning::ProgressCallback&) override {
    ++calls;
    stap::planning::PlanResult r;
    r.predicted_success = 0.25;
    return r;
  }
};

TEST(Candidates, TheWinnersPlanIsReusedOnceThenThePlannerPlans) {
  CountingPlanner inner;
  stap::planning::PlanResult first;
  first.predicted_success = 0.75;
  first.q_std = {0.1, 0.2};
  EXPECT_DOUBLE_EQ(plan_uncertainty(first), 0.3);
  ReusedFirstPlan planner(inner, first);
  const stap::planning::PlanningProblem problem;
  EXPECT_EQ(planner.plan(problem, {}, 0).predicted_success, 0.75);
  EXPECT_EQ(inner.calls, 0);
  EXPECT_EQ(planner.plan(problem, {}, 1).predicted_success, 0.25);
  EXPECT_EQ(inner.calls, 1);
}

}  // namespace
}  // namespace executive
