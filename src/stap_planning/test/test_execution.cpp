// Closed- and open-loop execution against a toy TaskSimulator, and the oracle planning in it.

#include "stap_planning/execution.hpp"

#include <gtest/gtest.h>

#include "stap_planning/planner_presets.hpp"
#include "toy_models.hpp"

namespace stap::planning {
namespace {

SceneObject object(const std::string& name, ObjectKind kind, double x) {
  SceneObject o;
  o.name = name;
  o.kind = kind;
  o.state.pose.position = {x, 0.0, 0.05};
  o.state.box_size = {0.05, 0.05, 0.05};
  return o;
}

// A world whose only state is a counter of successful steps (kept in the table's x). Step k succeeds when
// its action[0] lies in [lo_k, lo_k + 0.1]; the failing step is reported with a reason.
class ToyWorld : public TaskSimulator {
 public:
  explicit ToyWorld(std::vector<float> windows) : windows_(std::move(windows)) {
    state_.objects = {object("table", ObjectKind::kTable, 0.0), object("box", ObjectKind::kBox, 0.5),
                      object("hook", ObjectKind::kHook, 0.4)};
  }
  WorldSnapshot snapshot() const override { return state_; }
  void restore(const WorldSnapshot& s) override { state_ = s; ++restores; }
  TaskStepOutcome execute(const SkeletonStep&, const ActionVector& action) override {
    ++executions;
    const int k = static_cast<int>(std::lround(state_.objects[0].state.pose.position.x()));
    const float lo = windows_[static_cast<std::size_t>(k) % windows_.size()];
    TaskStepOutcome out;
    if (action[0] >= lo && action[0] <= lo + 0.1f) {
      out.reward = 1.0;
      state_.objects[0].state.pose.position.x() += 1.0;
    } else {
      out.failure_reason = "missed";
      out.failure_message = "action outside the window";
    }
    out.state = state_;
    return out;
  }
  long executions = 0, restores = 0;

 private:
  std::vector<float> windows_;
  WorldSnapshot state_;
};

// Counts plan() calls and plans the constant action 0.05 (inside a window [0, 0.1], outside [0.5, 0.6]).
class ConstantPlanner : public Planner {
 public:
  std::string name() const override { return "constant"; }
  PlanResult plan(const PlanningProblem& problem, const PlanningTermination&, std::uint64_t,
                  const ProgressCallback&) override {
    ++calls;
    horizons.push_back(problem.horizon());
    PlanResult r;
    r.status = PlanStatus::kSolved;
    r.actions = nn::MatrixF::Constant(problem.horizon(), 4, 0.05f);
    r.q_mean.assign(static_cast<std::size_t>(problem.horizon()), 0.8);
    r.q_std.assign(static_cast<std::size_t>(problem.horizon()), 0.0);
    return r;
  }
  int calls = 0;
  std::vector<int> horizons;
};

const std::vector<SkeletonStep> kSkeleton{{"pick", {"box", "table"}}, {"place", {"box", "table"}},
                                         {"pick", {"hook", "table"}}};

TEST(Execution, ClosedLoopReplansTheRestAndStopsAtTheFirstFailure) {
  ToyWorld world({0.0f, 0.0f, 0.5f});  // the third step needs [0.5, 0.6]
  ConstantPlanner planner;
  std::vector<std::string> seen;
  const EpisodeResult e = execute_skeleton(world, TableSkillSignatures{}, planner, kSkeleton, {}, nullptr, {},
                                           [&](const ExecutedStep& s) { seen.push_back(s.call.to_string()); });
  EXPECT_EQ(planner.horizons, (std::vector<int>{3, 2, 1}));
  ASSERT_EQ(e.steps.size(), 3u);
  EXPECT_EQ(e.steps[2].failure_reason, "missed");
  EXPECT_FALSE(e.success());
  EXPECT_NEAR(e.subgoal_completion(), 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(e.predicted_success(), 0.8 * 0.8 * 0.8, 1e-12);
  EXPECT_EQ(e.states.size(), 4u);
  EXPECT_EQ(seen.back(), "pick(hook, table)");

  ToyWorld early({0.5f});  // the first step fails: nothing more is executed
  const EpisodeResult f = execute_skeleton(early, TableSkillSignatures{}, planner, kSkeleton, {});
  EXPECT_EQ(f.steps.size(), 1u);
  EXPECT_EQ(early.executions, 1);
  EXPECT_DOUBLE_EQ(f.subgoal_completion(), 0.0);
}

TEST(Execution, OpenLoopPlansOnce) {
  ToyWorld world({0.0f});
  ConstantPlanner planner;
  ExecutionOptions options;
  options.closed_loop = false;
  const EpisodeResult e = execute_skeleton(world, TableSkillSignatures{}, planner, kSkeleton, options);
  EXPECT_EQ(planner.calls, 1);
  EXPECT_TRUE(e.success());
  EXPECT_DOUBLE_EQ(e.subgoal_completion(), 1.0);
}

TEST(Execution, InvalidSkeletonIsRefusedBeforeAnythingMoves) {
  ToyWorld world({0.0f});
  ConstantPlanner planner;
  const std::vector<std::vector<SkeletonStep>> bad{
      {},                                         // empty
      {{"fly", {"box", "table"}}},                // unknown skill
      {{"pick", {"box"}}},                        // wrong arity
      {{"pick", {"ghost", "table"}}},             // unknown object
      {{"pick", {"box", "box"}}},                 // repeated object
  };
  for (const auto& skeleton : bad) {
    EXPECT_THROW(execute_skeleton(world, TableSkillSignatures{}, planner, skeleton, {}), InvalidArgumentError);
  }
  EXPECT_EQ(world.executions, 0);
  EXPECT_EQ(planner.calls, 0);
}

TEST(Execution, OracleFindsAPlanInTheSimulatorAndItsPredictionHolds) {
  ToyWorld world({0.3f, -0.2f});
  test::ToyModels models;  // only for the oracle's policy initialisation
  PlannerPreset preset;
  preset.oracle.init = "random";
  preset.oracle.initial_sigma = 1.0;
  std::unique_ptr<Planner> oracle = make_planner("oracle", preset, models, &world);
  const std::vector<SkeletonStep> two{{"pick", {"box", "table"}}, {"place", {"box", "table"}}};
  const WorldSnapshot start = world.snapshot();
  const PlanningProblem problem = make_planning_problem(start, two, TableSkillSignatures{});
  const PlanResult plan = oracle->plan(problem, {}, 2);
  EXPECT_DOUBLE_EQ(plan.predicted_success, 1.0);
  EXPECT_GT(world.restores, 100);
  EXPECT_EQ(world.snapshot().objects[0].state.pose.position.x(), start.objects[0].state.pose.position.x());

  ExecutionOptions options;
  options.closed_loop = false;
  const EpisodeResult e = execute_skeleton(world, TableSkillSignatures{}, *oracle, two, options);
  EXPECT_TRUE(e.success());
  EXPECT_THROW(make_planner("oracle", preset, models, nullptr), InvalidArgumentError);
}

}  // namespace
}  // namespace stap::planning
