// The planners on the shipped skill library (models/), in-process.

#include <gtest/gtest.h>

#include "stap_planning/planner_presets.hpp"

namespace stap::planning {
namespace {

SceneObject object(const std::string& name, ObjectKind kind, Eigen::Vector3d position) {
  SceneObject o;
  o.name = name;
  o.kind = kind;
  o.state.pose.position = position;
  return o;
}

// A Hook Reach-like scene: the hook in reach, the blue box beyond it.
WorldSnapshot hook_reach_scene() {
  WorldSnapshot s;
  s.objects.push_back(object("table", ObjectKind::kTable, {0.3, 0.0, -0.025}));
  SceneObject hook = object("hook", ObjectKind::kHook, {0.45, -0.1, 0.02});
  hook.state.head_length = 0.15;
  hook.state.handle_length = 0.4;
  hook.state.handle_y = -1.0;
  s.objects.push_back(hook);
  SceneObject box = object("blue_box", ObjectKind::kBox, {0.8, 0.1, 0.025});
  box.state.box_size = {0.05, 0.05, 0.05};
  s.objects.push_back(box);
  s.end_effector.position = {0.3, 0.0, 0.5};
  return s;
}

class LibraryPlanning : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { library_ = nn::SkillLibrary::load(STAP_PLANNING_MODELS_DIR).release(); }
  static void TearDownTestSuite() { delete library_; }
  static nn::SkillLibrary* library_;
};
nn::SkillLibrary* LibraryPlanning::library_ = nullptr;

TEST_F(LibraryPlanning, PolicyCemImprovesOnTheGreedyPolicy) {
  nn::ThreadPool pool(2);
  LibrarySkillModels models(*library_, &pool);
  const std::vector<SkeletonStep> skeleton{{"pick", {"hook", "table"}}, {"pull", {"blue_box", "hook"}},
                                           {"place", {"hook", "table"}}, {"pick", {"blue_box", "table"}}};
  const PlanningProblem problem = make_planning_problem(hook_reach_scene(), skeleton, models);
  ASSERT_EQ(problem.steps[1].argument_rows, (std::vector<int>{3, 2}));
  PlannerPreset preset;
  const PlanResult greedy = make_planner("greedy", preset, models)->plan(problem, {}, 4);
  const PlanResult cem = make_planner("policy_cem", preset, models)->plan(problem, {}, 4);
  ASSERT_TRUE(cem.has_plan());
  EXPECT_EQ(cem.actions.rows(), 4);
  EXPECT_LE(cem.actions.cwiseAbs().maxCoeff(), 1.0f);
  EXPECT_GE(cem.predicted_success, greedy.predicted_success);
  EXPECT_GT(cem.predicted_success, 0.0);
  EXPECT_EQ(cem.samples, 10 * 1000);
  ASSERT_EQ(cem.predicted_states.size(), 5u);
  // ŝ_0 is the start itself, up to the normalisation round trip.
  EXPECT_NEAR((cem.predicted_states[0] - problem.initial_observation).cwiseAbs().maxCoeff(), 0.0, 1e-4);
  // Predicted success is the product of the per-step Q-values.
  double product = 1.0;
  for (double q : cem.q_mean) product *= q;
  EXPECT_NEAR(product, cem.predicted_success, 1e-4);
}

TEST_F(LibraryPlanning, UncertaintyObjectivesNeedAnUncertaintyModel) {
  LibrarySkillModels models(*library_, nullptr);  // loaded without uncertainty
  const PlanningProblem problem =
      make_planning_problem(hook_reach_scene(), {{"pick", {"hook", "table"}}}, models);
  EXPECT_FALSE(models.has_uncertainty(problem));
  EXPECT_EQ(models.uncertainty_model(problem), "none");
  EXPECT_THROW(make_planner("ensemble_policy_cem", PlannerPreset{}, models)->plan(problem, {}, 0), InvalidArgumentError);
  EXPECT_THROW(check_method_uncertainty("scod_policy_cem", PlannerPreset{}, models, problem), InvalidArgumentError);
}

}  // namespace
}  // namespace stap::planning
