// Transit planning: a path around an obstacle the straight line hits, re-checked independently at 1 mm; the
// statuses of bad queries; a held hook carried over the rack; determinism; budgets; every planner by name.

#include <gtest/gtest.h>

#include <cstdio>

#include <atomic>
#include <cmath>

#include "scene_fixtures.hpp"
#include "stap_core/config.hpp"
#include "stap_core/errors.hpp"
#include "stap_motion/inverse_kinematics.hpp"
#include "stap_motion/transit_planner.hpp"

namespace stap::motion {
namespace {

using namespace testing;

const PandaModel kModel;

JointVector ik(const Eigen::Isometry3d& pose) {
  const IkResult r = solve_ik(kModel, pose, PandaModel::home());
  EXPECT_TRUE(r.ok()) << r.message;
  return r.joints;
}

/// A 45 cm high, 30 cm long wall across the table in front of the robot, between y = −0.25 and y = +0.25.
std::vector<SceneObject> wall_scene() {
  return {table(), box("wall", {0.3, 0.04, 0.45}, 0.5, 0.0)};
}

/// Re-checks a solved path with a fresh checker, without margin, at 1 mm (max_displacement spacing), and
/// checks that the clearance stays positive.
void expect_clear_path(const TransitResult& result, const std::vector<SceneObject>& scene,
                       const std::optional<AttachedObject>& attached = std::nullopt, double opening = 0.085) {
  ASSERT_TRUE(result.ok()) << asString(result.status) << ": " << result.message;
  ASSERT_GE(result.path.size(), 2u);
  CollisionCheckerOptions options;
  options.margin = 0.0;
  options.gripper_opening = opening;
  CollisionChecker fresh(kModel, scene, options);
  if (attached) fresh.attach(*attached);
  int checked = 0;
  double min_clearance = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < result.path.size(); ++i) {
    const JointVector& a = result.path[i];
    const JointVector& b = result.path[i + 1];
    const int n = std::max(1, static_cast<int>(std::ceil(fresh.max_displacement(a, b) / 0.001)));
    for (int k = 0; k <= n; ++k) {
      const JointVector q = a + (static_cast<double>(k) / n) * (b - a);
      ASSERT_TRUE(kModel.within_limits(q, 1e-9));
      const CollisionReport r = fresh.check(q);
      ASSERT_FALSE(r.collision) << "segment " << i << " step " << k << "/" << n << ": " << r.robot_part << " hits "
                                << r.object;
      if (k % 25 == 0) min_clearance = std::min(min_clearance, fresh.signed_distance(q).distance);
      ++checked;
    }
  }
  EXPECT_GT(checked, 100);
  EXPECT_GT(min_clearance, 0.0);
  // The trajectory follows the path: starts and ends on it, and respects the limits at its knots.
  EXPECT_LT((result.trajectory.sample(0).position - result.path.front()).norm(), 1e-12);
  EXPECT_LT((result.trajectory.sample(result.trajectory.duration()).position - result.path.back()).norm(), 1e-12);
}

TEST(TransitPlanner, GoesAroundAWallTheStraightLineHits) {
  const auto scene = wall_scene();
  CollisionChecker checker(kModel, scene);
  const JointVector start = ik(top_down(0.5, -0.25, 0.25));
  const JointVector goal = ik(top_down(0.5, 0.25, 0.25));
  const TransitPlanner planner;
  ASSERT_FALSE(planner.segment_free(checker, start, goal)) << "the wall must block the straight line";
  const TransitResult result = planner.plan(checker, start, goal);
  ASSERT_TRUE(result.ok()) << asString(result.status) << ": " << result.message;
  EXPECT_FALSE(result.straight_line);
  EXPECT_EQ(result.planner, "RRTConnect");
  EXPECT_EQ(result.path.front(), start);
  EXPECT_EQ(result.path.back(), goal);
  EXPECT_GE(result.path.size(), 3u);
  EXPECT_LE(static_cast<int>(result.path.size()), result.raw_waypoints) << "simplification never adds waypoints";
  EXPECT_GT(result.collision_checks, 0);
  EXPECT_GT(result.trajectory.duration(), 0.0);
  expect_clear_path(result, scene);
}

TEST(TransitPlanner, TakesTheStraightLineWhenItIsFree) {
  CollisionChecker checker(kModel, {table()});
  const JointVector start = ik(top_down(0.5, -0.25, 0.3));
  const JointVector goal = ik(top_down(0.5, 0.25, 0.3));
  const TransitResult result = TransitPlanner().plan(checker, start, goal);
  ASSERT_TRUE(result.ok()) << result.message;
  EXPECT_TRUE(result.straight_line);
  EXPECT_EQ(result.path.size(), 2u);
  EXPECT_EQ(result.planner, "");
}

TEST(TransitPlanner, PlansToAPoseThroughIk) {
  const auto scene = wall_scene();
  CollisionChecker checker(kModel, scene);
  const JointVector start = ik(top_down(0.5, -0.25, 0.25));
  const Eigen::Isometry3d target = top_down(0.45, 0.25, 0.2, 0.3);
  const TransitResult result = TransitPlanner().plan_to_pose(checker, start, target);
  expect_clear_path(result, scene);
  const Eigen::Isometry3d reached = kModel.end_effector_pose(result.path.back());
  EXPECT_LT((reached.translation() - target.translation()).norm(), 1e-4);
  EXPECT_LT(Eigen::AngleAxisd(reached.linear().transpose() * target.linear()).angle(), 1e-3);
  EXPECT_EQ(result.goal, result.path.back());
  EXPECT_GE(result.ik_time, 0.0);
}

TEST(TransitPlanner, ReportsUnreachableAndCollidingGoalsAndBadStarts) {
  const auto scene = wall_scene();
  CollisionChecker checker(kModel, scene);
  const TransitPlanner planner;
  const JointVector start = ik(top_down(0.5, -0.25, 0.25));
  // Beyond the arm's reach.
  TransitResult r = planner.plan_to_pose(checker, start, top_down(1.6, 0.0, 0.3));
  EXPECT_EQ(r.status, TransitStatus::kNoIk) << r.message;
  EXPECT_FALSE(r.message.empty());
  // Inside the wall: every IK solution collides.
  r = planner.plan_to_pose(checker, start, top_down(0.5, 0.0, 0.2));
  EXPECT_EQ(r.status, TransitStatus::kGoalInCollision) << r.message;
  EXPECT_NE(r.message.find("wall"), std::string::npos) << r.message;
  // A joint goal in the wall; the same as a start.
  const JointVector in_wall = ik(top_down(0.5, 0.0, 0.2));
  r = planner.plan(checker, start, in_wall);
  EXPECT_EQ(r.status, TransitStatus::kGoalInCollision) << r.message;
  r = planner.plan(checker, in_wall, start);
  EXPECT_EQ(r.status, TransitStatus::kStartInCollision) << r.message;
  // Outside the joint limits.
  JointVector beyond = start;
  beyond[3] = 0.5;
  r = planner.plan(checker, start, beyond);
  EXPECT_EQ(r.status, TransitStatus::kGoalOutOfLimits) << r.message;
  EXPECT_NE(r.message.find("joint 4"), std::string::npos) << r.message;
  r = planner.plan(checker, beyond, start);
  EXPECT_EQ(r.status, TransitStatus::kStartOutOfLimits) << r.message;
  // Not finite: an error, not a status.
  JointVector nan = start;
  nan[0] = std::nan("");
  EXPECT_THROW(planner.plan(checker, start, nan), InvalidArgumentError);
  Eigen::Isometry3d skewed = top_down(0.5, 0.2, 0.3);
  skewed.linear()(0, 0) = 3.0;
  EXPECT_THROW(planner.plan_to_pose(checker, start, skewed), InvalidArgumentError);
  EXPECT_STREQ(asString(TransitStatus::kNoIk), "no_ik");
  EXPECT_STREQ(asString(TransitStatus::kSolved), "solved");
}

TEST(TransitPlanner, CarriesAHeldHookOverTheRackWithoutHittingIt) {
  // The hook held by its handle (hook-local (−0.1, −0.09, 0) at the end effector), a rack between the start
  // and the goal, both 14 cm above the table: the hook would sweep through the rack's legs and top.
  const std::vector<SceneObject> scene{table(), rack(0.5, 0.0)};
  const Eigen::Isometry3d hook_in_ee = [] {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
    t.translation() = Eigen::Vector3d(0.1, -0.09, 0.0);
    return t;
  }();
  const AttachedObject held{hook(0, 0), hook_in_ee};
  CollisionCheckerOptions options;
  options.gripper_opening = 0.04;
  CollisionChecker checker(kModel, scene, options);
  checker.attach(held);
  const JointVector start = ik(top_down(0.45, -0.45, 0.14));
  const JointVector goal = ik(top_down(0.45, 0.45, 0.14));
  const TransitPlanner planner;
  ASSERT_FALSE(checker.in_collision(start)) << checker.check(start).robot_part << " / " << checker.check(start).object;
  ASSERT_FALSE(checker.in_collision(goal)) << checker.check(goal).robot_part << " / " << checker.check(goal).object;
  // The straight line hits the rack (with the hook or the arm).
  bool hits_rack = false;
  for (int k = 0; k <= 100 && !hits_rack; ++k) {
    const CollisionReport c = checker.check(start + (k / 100.0) * (goal - start));
    hits_rack = c.collision && c.object == "rack";
  }
  ASSERT_TRUE(hits_rack);
  const TransitResult result = planner.plan(checker, start, goal);
  expect_clear_path(result, scene, held, 0.04);
  EXPECT_FALSE(result.straight_line);
}

TEST(TransitPlanner, IsDeterministicForASeed) {
  const auto scene = wall_scene();
  const JointVector start = ik(top_down(0.5, -0.25, 0.25));
  const JointVector goal = ik(top_down(0.5, 0.25, 0.25));
  TransitPlannerConfig config;
  config.seed = 42;
  // A budget no query reaches, even in a Debug build: the paths then depend on the seed alone.
  config.time_limit = 60.0;
  const auto run = [&](const TransitPlannerConfig& c) {
    CollisionChecker checker(kModel, scene);
    return TransitPlanner(c).plan(checker, start, goal);
  };
  const TransitResult a = run(config);
  const TransitResult b = run(config);
  ASSERT_TRUE(a.ok() && b.ok()) << a.message << " / " << b.message;
  ASSERT_EQ(a.path.size(), b.path.size());
  for (std::size_t i = 0; i < a.path.size(); ++i) EXPECT_EQ(a.path[i], b.path[i]) << "waypoint " << i;
  EXPECT_EQ(a.collision_checks, b.collision_checks);
  EXPECT_EQ(a.raw_waypoints, b.raw_waypoints);
  config.seed = 43;
  const TransitResult c = run(config);
  ASSERT_TRUE(c.ok());
  EXPECT_TRUE(c.raw_waypoints != a.raw_waypoints || c.collision_checks != a.collision_checks ||
              c.path.size() != a.path.size() || c.path[1] != a.path[1])
      << "another seed, another path";
}

TEST(TransitPlanner, StopsOnItsBudgetsAndOnCancellation) {
  const auto scene = wall_scene();
  CollisionChecker checker(kModel, scene);
  const JointVector start = ik(top_down(0.5, -0.25, 0.25));
  const JointVector goal = ik(top_down(0.5, 0.25, 0.25));
  const TransitPlanner planner;
  TransitResult r = planner.plan(checker, start, goal, TerminationCondition().max_checks(40));
  EXPECT_EQ(r.status, TransitStatus::kTimeout) << r.message;
  EXPECT_NE(r.message.find("check budget"), std::string::npos) << r.message;
  std::atomic<bool> cancel{true};
  r = planner.plan(checker, start, goal, TerminationCondition().cancel_on(&cancel));
  EXPECT_EQ(r.status, TransitStatus::kCancelled) << r.message;
  r = planner.plan(checker, start, goal, TerminationCondition::after(1e-6));
  EXPECT_EQ(r.status, TransitStatus::kTimeout) << r.message;
  EXPECT_LT(r.total_time, 0.5);
}

TEST(TransitPlanner, EveryNamedPlannerSolvesTheWall) {
  const auto scene = wall_scene();
  const JointVector start = ik(top_down(0.5, -0.25, 0.25));
  const JointVector goal = ik(top_down(0.5, 0.25, 0.25));
  for (const std::string& name : transit_planner_names()) {
    TransitPlannerConfig config;
    config.planner = name;
    CollisionChecker checker(kModel, scene);
    // A collision-check budget, not wall time: the same cut-off in Release and Debug builds (RRT, the
    // slowest, needs about 490k checks for this query).
    const TransitResult r =
        TransitPlanner(config).plan(checker, start, goal, TerminationCondition().max_checks(2000000));
    EXPECT_EQ(r.planner, name);
    expect_clear_path(r, scene);
  }
}

TEST(TransitPlannerConfig, ValidatesAndLoadsNamedParameters) {
  TransitPlannerConfig config;
  EXPECT_NO_THROW(config.validate());
  config.planner = "FMT";
  EXPECT_THROW(config.validate(), InvalidArgumentError);
  EXPECT_THROW(TransitPlanner{config}, InvalidArgumentError);
  TransitPlannerConfig loaded;
  stap::config::load_config(YAML::Load("{planner: PRM, time_limit: 2.5, resolution: 0.002}"), loaded);
  EXPECT_EQ(loaded.planner, "PRM");
  EXPECT_DOUBLE_EQ(loaded.time_limit, 2.5);
  EXPECT_THROW(stap::config::load_config(YAML::Load("{planner: FMT}"), loaded), ConfigError);
  EXPECT_THROW(stap::config::load_config(YAML::Load("{resolution: 0.5}"), loaded), ConfigError);
  EXPECT_THROW(stap::config::load_config(YAML::Load("{velocity_scale: 0}"), loaded), ConfigError);
}

}  // namespace
}  // namespace stap::motion
