#include "stap_core/snapshot.hpp"

#include <gtest/gtest.h>

namespace stap {
namespace {

WorldSnapshot example_snapshot() {
  WorldSnapshot snapshot;
  Pose table_pose;
  table_pose.position = Eigen::Vector3d(0.3, 0.0, -0.025);
  Pose box_pose;
  box_pose.position = Eigen::Vector3d(0.5, 0.1, 0.059);
  snapshot.objects = {{"table", ObjectKind::kTable, ObjectState{table_pose}},
                      {"red_box", ObjectKind::kBox, ObjectState::box_shaped(box_pose, {0.05, 0.05, 0.118})}};
  snapshot.end_effector.position = Eigen::Vector3d(0.4, 0.0, 0.4);
  snapshot.end_effector.orientation = top_down_quaternion(0.0);
  return snapshot;
}

TEST(WorldSnapshot, Defaults) {
  const WorldSnapshot snapshot;
  EXPECT_EQ(snapshot.arm_joints, kHomeArmJoints);
  EXPECT_DOUBLE_EQ(snapshot.arm_joints[3], -2.28);
  EXPECT_DOUBLE_EQ(snapshot.gripper_opening, 0.085);
  EXPECT_FALSE(snapshot.holding());
  EXPECT_TRUE(snapshot.grasp_transform.isometry().matrix().isIdentity(0.0));
}

TEST(WorldSnapshot, ObservationMatchesMakeObservation) {
  const WorldSnapshot snapshot = example_snapshot();
  EXPECT_EQ(snapshot.observation(), make_observation(snapshot.end_effector, snapshot.objects));
  EXPECT_EQ(count_object_rows(snapshot.observation()), 2);
}

TEST(WorldSnapshot, FindObject) {
  const WorldSnapshot snapshot = example_snapshot();
  ASSERT_NE(snapshot.find_object("red_box"), nullptr);
  EXPECT_EQ(snapshot.find_object("red_box")->kind, ObjectKind::kBox);
  EXPECT_EQ(snapshot.find_object("hook"), nullptr);
}

TEST(WorldSnapshot, ExactEquality) {
  const WorldSnapshot a = example_snapshot();
  WorldSnapshot b = a;
  EXPECT_EQ(a, b);
  b.arm_joints[6] = 1e-12;
  EXPECT_NE(a, b);
  b = a;
  b.held_object = "red_box";
  EXPECT_NE(a, b);
  b = a;
  b.gripper_opening = 0.04;
  EXPECT_NE(a, b);
}

TEST(WorldSnapshot, ApproxEquality) {
  const WorldSnapshot a = example_snapshot();
  WorldSnapshot b = a;
  b.objects[1].state.pose.position.x() += 1e-8;
  b.end_effector.orientation = a.end_effector.orientation * yaw_quaternion(1e-8);
  b.arm_joints[0] += 1e-8;
  EXPECT_TRUE(approx_equal(a, b));
  EXPECT_FALSE(approx_equal(a, b, 1e-10, 1e-10));
  // The grasp transform only matters while something is held.
  b = a;
  b.grasp_transform.position.z() = 0.1;
  EXPECT_TRUE(approx_equal(a, b));
  WorldSnapshot held_a = a;
  held_a.held_object = "red_box";
  WorldSnapshot held_b = b;
  held_b.held_object = "red_box";
  EXPECT_FALSE(approx_equal(held_a, held_b));
  // Different object lists never compare equal.
  b = a;
  b.objects.pop_back();
  EXPECT_FALSE(approx_equal(a, b));
  b = a;
  b.objects[1].name = "blue_box";
  EXPECT_FALSE(approx_equal(a, b));
}

}  // namespace
}  // namespace stap
