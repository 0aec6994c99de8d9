// Each primitive succeeds with its heuristic on canonical scenes and fails for the right reason on crafted ones.

#include <gtest/gtest.h>

#include <cmath>

#include "stap_sim/action_scaling.hpp"
#include "stap_sim/heuristics.hpp"
#include "stap_sim/scene.hpp"
#include "stap_sim/simulator.hpp"

namespace stap::sim {
namespace {

constexpr Action kBoxGrasp{0.0, 0.0, 0.0, -0.5};
constexpr Action kHandleGraspPull{-0.6, -0.9, 0.0, -0.5};
constexpr Action kHandleGraspPush{0.4, -0.9, 0.0, -0.5};

double radius(const Pose& p) { return p.position.head<2>().norm(); }

const Pose& pose_of(const WorldSnapshot& s, const std::string& name) {
  const SceneObject* o = s.find_object(name);
  EXPECT_NE(o, nullptr) << name;
  return o->state.pose;
}

class PrimitiveTest : public ::testing::Test {
 protected:
  PrimitiveResult run(const std::string& skill, std::vector<std::string> args, const Action& action) {
    return sim_.execute(PrimitiveCall{skill, std::move(args), action});
  }
  PrimitiveResult run_heuristic(Skill skill, std::vector<std::string> args) {
    const Action a = heuristic_action(skill, sim_.snapshot(), args, rng_);
    return run(to_string(skill), std::move(args), a);
  }
  void expect_success(const PrimitiveResult& r) {
    EXPECT_TRUE(r.success()) << to_string(r.failure) << ": " << r.message;
    EXPECT_EQ(r.reward, 1.0);
    EXPECT_GT(r.steps, 0);
    EXPECT_GT(r.simulated_time, 0.0);
    EXPECT_GT(r.wall_time, 0.0);
  }

  Simulator sim_;
  std::mt19937_64 rng_{7};
};

TEST_F(PrimitiveTest, PickSucceedsWithHeuristicAndLiftsTheBox) {
  for (int seed = 0; seed < 5; ++seed) {
    std::mt19937_64 scene_rng(seed);
    sim_.reset(pick_scene(scene_rng), seed);
    const Pose before = pose_of(sim_.snapshot(), "blue_box");
    const PrimitiveResult r = run_heuristic(Skill::kPick, {"red_box", "table"});
    expect_success(r);
    EXPECT_EQ(r.state.held_object, "red_box");
    // Lifted with the hand to the post-grasp pose at z = 0.4 (box centre = end-effector height).
    EXPECT_NEAR(pose_of(r.state, "red_box").position.z(), 0.4, 0.01);
    EXPECT_NEAR(r.state.end_effector.position.z(), 0.4, 1e-3);
    EXPECT_LT(r.state.gripper_opening, 0.06);
    EXPECT_LT((pose_of(r.state, "blue_box").position - before.position).norm(), 1e-3);
  }
}

TEST_F(PrimitiveTest, PlaceOnRackAndTableSucceedsWithHeuristic) {
  for (const char* target : {"rack", "table"}) {
    std::mt19937_64 scene_rng(3);
    sim_.reset(place_scene(scene_rng), 3);
    ASSERT_TRUE(run("pick", {"red_box", "table"}, kBoxGrasp).success());
    const PrimitiveResult r = run_heuristic(Skill::kPlace, {"red_box", target});
    expect_success(r);
    EXPECT_FALSE(r.state.holding());
    const Pose box = pose_of(r.state, "red_box");
    const double top = std::string(target) == "rack" ? kRackHeight : 0.0;
    EXPECT_NEAR(box.position.z(), top + 0.5 * default_box_size("red_box").z(), 3e-3) << target;
    EXPECT_GT((box.orientation * Eigen::Vector3d::UnitZ()).z(), 0.999) << target;
  }
}

TEST_F(PrimitiveTest, PullBringsTheBoxIntoTheWorkspace) {
  for (int seed = 0; seed < 3; ++seed) {
    std::mt19937_64 scene_rng(seed);
    sim_.reset(pull_scene(scene_rng), seed);
    ASSERT_TRUE(run("pick", {"hook", "table"}, kHandleGraspPull).success());
    const Pose before = pose_of(sim_.snapshot(), "red_box");
    ASSERT_GE(radius(before), 0.70) << "canonical pull scene starts beyond the workspace";
    const PrimitiveResult r = run_heuristic(Skill::kPull, {"red_box", "hook"});
    expect_success(r);
    const Pose after = pose_of(r.state, "red_box");
    EXPECT_LT(radius(after), 0.70);
    EXPECT_GE(after.position.x(), 0.40);
    EXPECT_LT(radius(after), radius(before) - 0.1);
    EXPECT_EQ(r.state.held_object, "hook");
  }
}

TEST_F(PrimitiveTest, PushPutsTheBoxUnderTheRack) {
  for (int seed = 0; seed < 3; ++seed) {
    std::mt19937_64 scene_rng(seed);
    sim_.reset(push_scene(scene_rng), seed);
    ASSERT_TRUE(run("pick", {"hook", "table"}, kHandleGraspPush).success());
    const Pose before = pose_of(sim_.snapshot(), "red_box");
    const PrimitiveResult r = run_heuristic(Skill::kPush, {"red_box", "hook", "rack"});
    expect_success(r);
    const Pose after = pose_of(r.state, "red_box");
    const Pose rack = pose_of(r.state, "rack");
    EXPECT_GT(radius(after), radius(before) + 0.1);
    EXPECT_LT(std::abs(after.position.x() - rack.position.x()), 0.5 * kRackSizeX);
    EXPECT_LT(std::abs(after.position.y() - rack.position.y()), 0.5 * kRackSizeY);
    EXPECT_LT((rack.position - pose_of(sim_.snapshot(), "rack").position).norm(), 0.05);
  }
}

TEST_F(PrimitiveTest, PickOfTheHookByHandleOrHeadSucceedsWithHeuristic) {
  int handle = 0, head = 0;
  for (int seed = 0; seed < 12; ++seed) {
    std::mt19937_64 scene_rng(seed);
    sim_.reset(pull_scene(scene_rng), seed);
    const Action a = heuristic_action(Skill::kPick, sim_.snapshot(), {"hook", "table"}, rng_);
    (a[3] > 0.0 ? head : handle) += 1;  // θ = π/2 (normalised 0.5) is the head grasp
    const PrimitiveResult r = run("pick", {"hook", "table"}, a);
    expect_success(r);
    EXPECT_EQ(r.state.held_object, "hook");
  }
  EXPECT_GT(handle, 0);
  EXPECT_GT(head, 0);
}

TEST_F(PrimitiveTest, PickOutsideTheWorkspaceFailsBeforeMoving) {
  sim_.reset({make_table(), make_box("red_box", default_box_size("red_box"), 0.30, 0.0, 0.0)}, 0);
  const WorldSnapshot before = sim_.snapshot();
  const PrimitiveResult r = run("pick", {"red_box", "table"}, kBoxGrasp);
  EXPECT_EQ(r.failure, FailureReason::kOutOfWorkspace);
  EXPECT_EQ(r.reward, 0.0);
  EXPECT_NE(r.message.find("red_box"), std::string::npos) << r.message;
  EXPECT_EQ(r.state.arm_joints, before.arm_joints) << "the arm must not move";
}

TEST_F(PrimitiveTest, PickWithABlockedApproachReportsTheObstacle) {
  // A second box 7 cm beside the target along the pads' closing axis: a pad descends onto it.
  const Eigen::Vector3d size = default_box_size("red_box");
  sim_.reset({make_table(), make_box("red_box", size, 0.50, 0.0, 0.0), make_box("blue_box", size, 0.50, 0.07, 0.0)},
             0);
  const PrimitiveResult r = run("pick", {"red_box", "table"}, kBoxGrasp);
  EXPECT_EQ(r.failure, FailureReason::kCollision) << r.message;
  EXPECT_NE(r.message.find("blue_box"), std::string::npos) << r.message;
  EXPECT_FALSE(r.state.holding());
}

TEST_F(PrimitiveTest, PickBesideTheObjectClosesFully) {
  sim_.reset({make_table(), make_box("red_box", default_box_size("red_box"), 0.50, 0.0, 0.0)}, 0);
  // x offset +0.2 m along the box: the pads close on air.
  const PrimitiveResult r = run("pick", {"red_box", "table"}, {1.0, 0.0, 0.0, -0.5});
  EXPECT_EQ(r.failure, FailureReason::kGraspFailed) << r.message;
  EXPECT_NE(r.message.find("closed fully"), std::string::npos) << r.message;
}

TEST_F(PrimitiveTest, MidAirPlaceIsDroppedTooHigh) {
  // The squat yellow box grasped low (z offset −0.05 m, clamped above the table) hangs only ~2 cm below the
  // hand; released with the hand at the top of the z range, 0.1 m above the rack, it would fall ~8 cm.
  sim_.reset({make_table(), make_rack(0.44, -0.33, M_PI / 2),
              make_box("yellow_box", default_box_size("yellow_box"), 0.5, 0.1, 0.0)},
             1);
  const PrimitiveResult pick = run("pick", {"yellow_box", "table"}, {0.0, 0.0, -1.0, -0.5});
  ASSERT_TRUE(pick.success()) << pick.message;
  const PrimitiveResult r = run("place", {"yellow_box", "rack"}, {0.0, 0.0, 1.0, -0.5});
  EXPECT_EQ(r.failure, FailureReason::kDroppedTooHigh) << r.message;
  EXPECT_NE(r.message.find("rack"), std::string::npos) << r.message;
  EXPECT_TRUE(r.state.holding()) << "nothing is released when the check fails";
}

TEST_F(PrimitiveTest, GraspingATallBoxLowJamsThePalmOnItsTop) {
  std::mt19937_64 scene_rng(1);
  sim_.reset(place_scene(scene_rng), 1);
  // The red box is 0.118 m tall: with the pads at its bottom the palm comes down on its top.
  const PrimitiveResult r = run("pick", {"red_box", "table"}, {0.0, 0.0, -1.0, -0.5});
  EXPECT_EQ(r.failure, FailureReason::kJammed) << r.message;
  EXPECT_NE(r.message.find("red_box"), std::string::npos) << r.message;
}

TEST_F(PrimitiveTest, PlaceOfAnObjectNotInHandFails) {
  std::mt19937_64 scene_rng(1);
  sim_.reset(place_scene(scene_rng), 1);
  const PrimitiveResult r = run("place", {"red_box", "rack"}, {0.0, 0.0, 0.0, -0.5});
  EXPECT_EQ(r.failure, FailureReason::kNotHolding);
}

TEST_F(PrimitiveTest, PullWithTheHookMissingTheBoxDoesNotMoveIt) {
  std::mt19937_64 scene_rng(2);
  sim_.reset(pull_scene(scene_rng), 2);
  ASSERT_TRUE(run("pick", {"hook", "table"}, kHandleGraspPull).success());
  const Pose before = pose_of(sim_.snapshot(), "red_box");
  // r_reach = 0 puts the head 0.16 m beyond the box; r_pull = −0.1 stops it short; θ = 0, y = 0.
  const Action a = normalize_action(Skill::kPull, {0.0, -0.1, 0.0, 0.0});
  const PrimitiveResult r = run("pull", {"red_box", "hook"}, a);
  EXPECT_TRUE(r.failure == FailureReason::kNotInWorkspace || r.failure == FailureReason::kInsufficientMotion)
      << to_string(r.failure) << ": " << r.message;
  EXPECT_NE(r.message.find("red_box"), std::string::npos);
  EXPECT_LT((pose_of(r.state, "red_box").position - before.position).norm(), 1e-3);
}

TEST_F(PrimitiveTest, PullLeavesABoxTenCentimetresBesideTheHookUntouched) {
  std::mt19937_64 scene_rng(4);
  std::vector<SceneObject> scene = pull_scene(scene_rng);
  sim_.reset(scene, 4);
  ASSERT_TRUE(run("pick", {"hook", "table"}, kHandleGraspPull).success());
  const WorldSnapshot held = sim_.snapshot();
  const std::vector<std::string> args{"red_box", "hook"};
  const Action a = heuristic_action(Skill::kPull, held, args, rng_);
  const std::array<double, 4> p = scale_action(Skill::kPull, a);
  const Pose target = pose_of(held, "red_box");
  const double phi = std::atan2(target.position.y(), target.position.x());
  const Eigen::Vector2d u(std::cos(phi), std::sin(phi)), n(-std::sin(phi), std::cos(phi));
  // The pull is radial, so the hook sweeps a band whose lateral extent is that of its rotated bbox corners.
  double lateral_max = -1e9;
  for (double cx : {-0.2, 0.2}) {
    for (double cy : {-0.11, 0.11}) {
      const Eigen::Vector2d corner = Eigen::Rotation2Dd(p[3]) * Eigen::Vector2d(cx, cy);
      lateral_max = std::max(lateral_max, p[2] + corner.y());
    }
  }
  // A bystander whose near face is 10 cm beyond the swept band, halfway along the pull.
  const Eigen::Vector3d size = default_box_size("blue_box");
  const Eigen::Vector2d at = target.position.head<2>() + (p[0] + 0.5 * p[1]) * u +
                             (lateral_max + 0.10 + 0.5 * size.y()) * n;
  WorldSnapshot with_bystander = held;
  with_bystander.objects.push_back(make_box("blue_box", size, at.x(), at.y(), phi));
  sim_.restore(with_bystander);
  const PrimitiveResult r = run("pull", args, a);
  EXPECT_TRUE(r.success()) << r.message;
  const Pose bystander_before = pose_of(with_bystander, "blue_box");
  const Pose bystander_after = pose_of(r.state, "blue_box");
  EXPECT_LT((bystander_after.position - bystander_before.position).norm(), 1e-3);
  EXPECT_LT(rotation_angle_between(bystander_after.orientation, bystander_before.orientation), 0.01);
}

TEST_F(PrimitiveTest, PushThatMissesTheRackIsNotUnder) {
  std::mt19937_64 scene_rng(5);
  std::vector<SceneObject> scene = push_scene(scene_rng);
  // Move the rack 0.3 m sideways: the radial push goes past its side.
  for (SceneObject& o : scene) {
    if (o.name == "rack") o.state.pose.position = Eigen::Vector3d(0.80, 0.30, kRackHeight);
  }
  sim_.reset(scene, 5);
  ASSERT_TRUE(run("pick", {"hook", "table"}, kHandleGraspPush).success());
  const Action a = normalize_action(Skill::kPush, {-0.275, 0.34, 0.0, 0.0});
  const PrimitiveResult r = run("push", {"red_box", "hook", "rack"}, a);
  EXPECT_EQ(r.failure, FailureReason::kNotUnderRack) << r.message;
  EXPECT_NE(r.message.find("rack"), std::string::npos);
}

TEST_F(PrimitiveTest, PaperEraPresetPicksAndPlaces) {
  Simulator paper(SimulationConfig::paper_era());
  CanonicalSceneOptions options;
  options.box_sizes = kBoxSizesPaper;
  std::mt19937_64 scene_rng(0);
  paper.reset(place_scene(scene_rng, options), 0);
  ASSERT_TRUE(paper.execute({"pick", {"red_box", "table"}, kBoxGrasp}).success());
  const Action a = heuristic_action(Skill::kPlace, paper.snapshot(), {"red_box", "rack"}, rng_);
  const PrimitiveResult r = paper.execute({"place", {"red_box", "rack"}, a});
  EXPECT_TRUE(r.success()) << r.message;
  EXPECT_NEAR(pose_of(r.state, "red_box").position.z(), kRackHeight + 0.04, 3e-3);
}

}  // namespace
}  // namespace stap::sim
