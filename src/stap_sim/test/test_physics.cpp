// White-box checks of the ODE world itself: resting contact, friction, compound bodies, robot bodies.

#include <gtest/gtest.h>

#include <cmath>

#include "stap_motion/inverse_kinematics.hpp"
#include "stap_sim/scene.hpp"
#include "stap_sim/simulation_config.hpp"
#include "world.hpp"

namespace stap::sim {
namespace {

WorldSnapshot scene_state(const std::vector<SceneObject>& objects) {
  WorldSnapshot s;
  s.objects = objects;
  return s;
}

double max_difference(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return std::max((a.translation() - b.translation()).cwiseAbs().maxCoeff(),
                  (a.linear() - b.linear()).cwiseAbs().maxCoeff());
}

class PhysicsTest : public ::testing::Test {
 protected:
  SimulationConfig config_;
  motion::PandaModel model_;
};

TEST_F(PhysicsTest, BoxRestsOnTableWithinSubMillimetre) {
  const Eigen::Vector3d size = default_box_size("red_box");
  const WorldSnapshot state = scene_state({make_table(), make_box("red_box", size, 0.5, 0.1, 0.3)});
  detail::World world(config_, model_, state, 0);
  for (int k = 0; k < static_cast<int>(2.0 / config_.time_step); ++k) world.step();
  const Pose p = world.object_pose(1);
  // The contact sits inside ODE's 1 mm surface layer plus the soft-CFM sink (ode_notes: 0.69 mm at 1/120 s).
  EXPECT_LT(p.position.z(), 0.5 * size.z() + 1e-5);
  EXPECT_GT(p.position.z(), 0.5 * size.z() - 1.5e-3);
  // Settling into the soft contact rocks the tall box a little (measured: 0.18 mm, 0.18°).
  EXPECT_NEAR(p.position.x(), 0.5, 5e-4);
  EXPECT_NEAR(p.position.y(), 0.1, 5e-4);
  EXPECT_LT(rotation_angle_between(p.orientation, yaw_quaternion(0.3)), 5e-3);
  EXPECT_FALSE(world.object_enabled(1)) << "a resting box should auto-disable";
}

TEST_F(PhysicsTest, SlidingBoxStopsAtCoulombDistance) {
  // The squat yellow box (0.057 wide, 0.066 tall) slides; a tall one tips, since μ = 0.71 > width/height.
  const Eigen::Vector3d size = default_box_size("yellow_box");
  const WorldSnapshot state = scene_state({make_table(), make_box("yellow_box", size, 0.3, 0.0, 0.0)});
  detail::World world(config_, model_, state, 0);
  for (int k = 0; k < 30; ++k) world.step();  // settle the contact first
  const double v0 = 0.8;
  dBodyEnable(world.object(1).body);
  dBodySetLinearVel(world.object(1).body, v0, 0, 0);
  const double x0 = world.object_pose(1).position.x();
  for (int k = 0; k < static_cast<int>(1.0 / config_.time_step); ++k) world.step();
  const double travelled = world.object_pose(1).position.x() - x0;
  // Pair friction = sqrt(0.5 · 1.0) (geometric mean of object and table); d = v² / (2 μ g).
  const double mu = std::sqrt(config_.friction_object * config_.friction_table);
  const double expected = v0 * v0 / (2.0 * mu * -config_.gravity);
  EXPECT_NEAR(travelled, expected, 0.1 * expected);
  EXPECT_LT(world.linear_speed(1), 1e-3);
  EXPECT_LT(rotation_angle_between(world.object_pose(1).orientation, Eigen::Quaterniond::Identity()), 0.02)
      << "a box sliding with friction must not tip over at this speed";
}

TEST_F(PhysicsTest, HookAndRackRestInTheirReferenceFrames) {
  const WorldSnapshot state = scene_state({make_table(), make_hook(0.45, -0.15, 0.4), make_rack(0.82, 0.0, 0.0)});
  detail::World world(config_, model_, state, 0);
  for (int k = 0; k < static_cast<int>(1.0 / config_.time_step); ++k) world.step();
  const Pose hook = world.object_pose(1);
  const Pose rack = world.object_pose(2);
  EXPECT_NEAR(hook.position.z(), kHookRadius, 1.5e-3);
  EXPECT_NEAR(hook.position.x(), 0.45, 1e-3);
  EXPECT_NEAR(rack.position.z(), kRackHeight, 1.5e-3);
  // Hook bounding box [0.40, 0.22, 0.04] about its frame; rack z range [−0.16, 0] below its frame.
  const Eigen::AlignedBox3d hook_box = world.object_aabb(1);
  EXPECT_NEAR(hook_box.min().z(), 0.0, 1.5e-3);
  EXPECT_NEAR(hook_box.max().z(), 2 * kHookRadius, 1.5e-3);
  const Eigen::AlignedBox3d rack_box = world.object_aabb(2);
  EXPECT_NEAR(rack_box.sizes().x(), kRackSizeX, 1e-3);
  EXPECT_NEAR(rack_box.sizes().y(), kRackSizeY, 1e-3);
  EXPECT_NEAR(rack_box.max().z(), kRackHeight, 1.5e-3);
  EXPECT_NEAR(rack_box.min().z(), 0.0, 1.5e-3);
}

// The drag grasp of Pull and Push (SimulationConfig::drag_stiffness): a held hook pushed sideways by a steady
// force settles F/k away from where the rigid grasp holds it, and does not sag under its own weight.
TEST_F(PhysicsTest, CompliantGraspIsASpringOfTheConfiguredStiffness) {
  WorldSnapshot state = scene_state({make_table(), make_hook(0.5, 0.0, 0.0)});
  state.objects[1].state.pose.position.z() = 0.3;  // in the air: no contact but the grasp
  const double force = 3.0;
  const auto deflection = [&](double stiffness) {
    detail::World world(config_, model_, state, 0);
    world.hold_robot(world.robot_frame(motion::PandaModel::home(), {0.0, 0.0}));
    world.attach(1);
    world.set_grasp_compliance(stiffness, config_.drag_damping);
    const Eigen::Vector3d start = world.object_pose(1).position;
    for (int k = 0; k < static_cast<int>(2.0 / config_.time_step); ++k) {
      dBodyAddForce(world.object(1).body, 0.0, force, 0.0);
      world.step();
    }
    return Eigen::Vector3d(world.object_pose(1).position - start);
  };
  const Eigen::Vector3d soft = deflection(config_.drag_stiffness);
  EXPECT_NEAR(soft.y(), force / config_.drag_stiffness, 0.2 * force / config_.drag_stiffness);
  EXPECT_LT(std::abs(soft.z()), 2e-3) << "the weight is compensated";
  const Eigen::Vector3d rigid = deflection(0.0);
  EXPECT_LT(rigid.norm(), 1e-3);
}

TEST_F(PhysicsTest, RobotBodiesFollowTheArmAndNeverSleep) {
  const WorldSnapshot state = scene_state({make_table()});
  detail::World world(config_, model_, state, 0);
  motion::JointVector q = motion::PandaModel::home();
  const detail::RobotFrame frame = world.robot_frame(q, {0.0, 0.0});
  world.hold_robot(frame);
  for (int k = 0; k < 200; ++k) world.step();
  // Still at the commanded pose after many idle steps (kinematic, gravity off, auto-disable off).
  EXPECT_LT(max_difference(world.hand_pose(), frame.hand), 1e-9);
  EXPECT_LT(max_difference(frame.end_effector, model_.end_effector_pose(q)), 1e-9);
}

TEST_F(PhysicsTest, KinematicHandWakesAndPushesASleepingBox) {
  // Lower the open gripper beside a sleeping box and sweep it sideways: the pad must wake and push the box
  // (velocity-mode kinematic bodies push dynamic ones, ode_notes P1/P5).
  const Eigen::Vector3d size = default_box_size("yellow_box");
  const WorldSnapshot state = scene_state({make_table(), make_box("yellow_box", size, 0.55, 0.0, 0.0)});
  detail::World world(config_, model_, state, 0);
  for (int k = 0; k < 60; ++k) world.step();
  ASSERT_FALSE(world.object_enabled(1)) << "the box should be asleep before the sweep";
  // Arm pose with the end effector at (0.55, −0.12, 0.04), yaw 0: the +y pad faces the box.
  motion::IkOptions ik;
  Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
  target.linear() = top_down_quaternion(0.0).toRotationMatrix();
  target.translation() = Eigen::Vector3d(0.55, -0.12, 0.04);
  const motion::IkResult start = motion::solve_ik(model_, target, motion::PandaModel::home(), ik);
  ASSERT_TRUE(start.ok()) << start.message;
  target.translation().y() = 0.02;
  const motion::IkResult end = motion::solve_ik(model_, target, start.joints, ik);
  ASSERT_TRUE(end.ok()) << end.message;
  const int steps = 120;  // 0.14 m in 1 s
  for (int k = 0; k < steps; ++k) {
    const double s0 = static_cast<double>(k) / steps, s1 = static_cast<double>(k + 1) / steps;
    const motion::JointVector q0 = start.joints + s0 * (end.joints - start.joints);
    const motion::JointVector q1 = start.joints + s1 * (end.joints - start.joints);
    world.drive_robot(world.robot_frame(q0, {0.0, 0.0}), world.robot_frame(q1, {0.0, 0.0}));
    world.step();
  }
  world.hold_robot(world.robot_frame(end.joints, {0.0, 0.0}));
  for (int k = 0; k < 60; ++k) world.step();
  EXPECT_GT(world.object_pose(1).position.y(), 0.03) << "the box was not pushed along +y";
}

}  // namespace
}  // namespace stap::sim
