#include "stap_data/held_out_evaluation.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "stap_core/errors.hpp"
#include "stap_data/dataset_action.hpp"
#include "stap_data/dataset_environment.hpp"

namespace stap::data {
namespace {

HeldOutEpisode episode(int index, bool feasible, std::vector<bool> successes) {
  HeldOutEpisode e;
  e.index = index;
  e.seed = 1000 + static_cast<std::uint64_t>(index);
  e.feasible = feasible;
  e.search_succeeded = feasible && index % 2 == 0;
  e.search_executions = e.search_succeeded ? 3 : 100;
  for (bool s : successes) {
    SkillEpisodeOutcome o;
    o.deterministic.success = s;
    o.deterministic.q_min = s ? 0.8 : 0.3;
    o.deterministic.q_mean = s ? 0.9 : 0.35;
    o.deterministic.failure = s ? "" : "collision";
    o.planner_like.success = !s;
    o.planner_like.q_min = s ? 0.25 : 0.75;
    o.planner_like.q_mean = 0.5;
    o.planner_like.failure = s ? "ik_failure" : "";
    e.skills.push_back(o);
  }
  return e;
}

TEST(HeldOutEvaluation, CsvRowsReadBackExactly) {
  const HeldOutEpisode e = episode(7, true, {true, false});
  const std::string row = held_out_csv_row(e);
  const HeldOutEpisode back = parse_held_out_csv_row(row, 2);
  EXPECT_EQ(held_out_csv_row(back), row);
  EXPECT_EQ(back.seed, e.seed);
  EXPECT_EQ(back.skills[1].deterministic.failure, "collision");
  EXPECT_EQ(back.skills[1].planner_like.failure, "");
  EXPECT_THROW(parse_held_out_csv_row(row, 3), InvalidArgumentError);
  EXPECT_THROW(parse_held_out_csv_row(row.substr(0, row.size() / 2), 2), InvalidArgumentError);
  EXPECT_NE(held_out_csv_header({"sac", "dataset"}).find("dataset.noisy.q_min"), std::string::npos);
}

TEST(HeldOutEvaluation, SummaryCountsSuccessOverallAndOnTheFeasibleSubset) {
  // Skill "a": succeeds on episodes 0 and 1 (both feasible); "b" on none. Episodes 2, 3 are infeasible.
  const std::vector<HeldOutEpisode> episodes{episode(0, true, {true, false}), episode(1, true, {true, false}),
                                             episode(2, false, {false, false}), episode(3, false, {false, false})};
  const HeldOutSummary s = summarize_held_out(episodes, {"a", "b"}, 10);
  EXPECT_EQ(s.episodes, 4);
  EXPECT_EQ(s.feasible_episodes, 2);
  EXPECT_EQ(s.search_executions, 3 + 100 + 100 + 100);
  // A skill succeeded in every episode ("b"'s planner-like action succeeds where its policy fails); the search
  // found a success in episode 0 only.
  EXPECT_DOUBLE_EQ(s.search_recall, 0.25);
  EXPECT_DOUBLE_EQ(s.skills[0].success_rate, 0.5);
  EXPECT_DOUBLE_EQ(s.skills[0].feasible_success_rate, 1.0);
  EXPECT_DOUBLE_EQ(s.skills[1].feasible_success_rate, 0.0);
  EXPECT_DOUBLE_EQ(s.skills[0].deterministic_min.auroc, 1.0);  // 0.8 for both successes, 0.3 for failures
  EXPECT_DOUBLE_EQ(s.skills[0].planner_like_min.auroc, 1.0);   // 0.75 for planner-like successes, 0.25 else
  EXPECT_DOUBLE_EQ(s.skills[0].planner_like_mean.auroc, 0.5);  // a constant mean Q ranks nothing
  EXPECT_THROW(summarize_held_out(episodes, {"a"}, 10), InvalidArgumentError);
}

TEST(HeldOutEvaluation, TheSearchStopsAtTheFirstSuccessAndDecidesFeasibilityWithoutSkills) {
  DatasetGeneratorConfig c;
  c.primitive = "pick";
  DatasetSkillEnvironment environment(c);
  HeldOutEvaluationConfig config;
  config.search_actions = 20;
  int calls = 0;
  const SearchSampler search = [&](std::mt19937_64& rng) {
    ++calls;
    const sim::Action a = dataset_action(sim::Skill::kPick, environment.scene().snapshot, environment.arguments(), rng);
    ActionVector v;
    for (int i = 0; i < kActionDimension; ++i) v[i] = static_cast<float>(a[static_cast<std::size_t>(i)]);
    return v;
  };
  int feasible = 0;
  for (int j = 0; j < 12; ++j) {
    calls = 0;
    const HeldOutEpisode e = evaluate_held_out_episode(environment, search, {}, config, j);
    EXPECT_EQ(e.search_executions, calls);
    EXPECT_LE(e.search_executions, config.search_actions);
    EXPECT_EQ(e.feasible, e.search_succeeded);  // no skills under test
    if (!e.feasible) {
      EXPECT_EQ(e.search_executions, config.search_actions);
    }
    feasible += e.feasible ? 1 : 0;
    // The same episode again: the same seed, the same search.
    const HeldOutEpisode again = evaluate_held_out_episode(environment, search, {}, config, j);
    EXPECT_EQ(again.seed, e.seed);
    EXPECT_EQ(again.search_executions, e.search_executions);
    EXPECT_EQ(again.feasible, e.feasible);
  }
  EXPECT_GT(feasible, 0);
  EXPECT_LT(feasible, 12);  // pick scenes beyond the workspace exist in the dataset's states
}

}  // namespace
}  // namespace stap::data
