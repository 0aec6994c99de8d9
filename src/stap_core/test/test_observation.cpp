#include "stap_core/observation.hpp"

#include <stdexcept>

#include <gtest/gtest.h>

namespace stap {
namespace {

std::vector<SceneObject> reference_scene() {
  Pose table_pose;
  table_pose.position = Eigen::Vector3d(0.3, 0.0, -0.025);
  Pose rack_pose;
  rack_pose.position = Eigen::Vector3d(0.44, -0.33, 0.16);
  rack_pose.orientation = yaw_quaternion(M_PI / 2);
  Pose hook_pose;
  hook_pose.position = Eigen::Vector3d(0.5, 0.2, 0.02);
  Pose box_pose;
  box_pose.position = Eigen::Vector3d(0.6, 0.1, 0.059);
  return {{"table", ObjectKind::kTable, ObjectState{table_pose}},
          {"rack", ObjectKind::kRack, ObjectState::box_shaped(rack_pose, {0.22, 0.32, 0.16})},
          {"hook", ObjectKind::kHook, ObjectState::hook_shaped(hook_pose, 0.2, 0.38, -1.0)},
          {"red_box", ObjectKind::kBox, ObjectState::box_shaped(box_pose, {0.05, 0.05, 0.118})}};
}

TEST(Observation, RowsFollowTheSceneOrder) {
  Pose ee;
  ee.position = Eigen::Vector3d(0.4, 0.0, 0.4);
  ee.orientation = top_down_quaternion(0.0);
  const auto scene = reference_scene();
  const Observation observation = make_observation(ee, scene);
  // Row 0: the end effector, pose only.
  EXPECT_DOUBLE_EQ(observation(0, 0), 0.4);
  EXPECT_DOUBLE_EQ(observation(0, 2), 0.4);
  EXPECT_NEAR(observation.row(0).segment<3>(3).norm(), M_PI, 1e-12);
  EXPECT_TRUE(observation.row(0).tail<6>().isZero(0.0));
  // Rows 1..4: table, rack, hook, box.
  for (std::size_t i = 0; i < scene.size(); ++i) {
    const auto features = scene[i].state.to_features();
    for (int f = 0; f < kObjectFeatures; ++f) EXPECT_DOUBLE_EQ(observation(i + 1, f), features[f]);
  }
  EXPECT_DOUBLE_EQ(observation(2, feature::kBoxSizeX + 1), 0.32);
  EXPECT_DOUBLE_EQ(observation(3, feature::kHandleY), -1.0);
  // Rows 5..7: empty.
  EXPECT_TRUE(observation.bottomRows(3).isZero(0.0));
  EXPECT_EQ(count_object_rows(observation), 4);
  EXPECT_TRUE(approx_equal(object_state_at(observation, 2), scene[1].state, 1e-12, 1e-9));
}

TEST(Observation, CountsRows) {
  EXPECT_EQ(count_object_rows(make_observation(Pose{}, {})), 0);
  auto scene = reference_scene();
  scene.resize(1);
  EXPECT_EQ(count_object_rows(make_observation(Pose{}, scene)), 1);
}

TEST(Observation, SevenObjectsFitEightDoNot) {
  std::vector<SceneObject> scene = reference_scene();
  while (scene.size() < 7) scene.push_back(scene.back());
  const Observation full = make_observation(Pose{}, scene);
  EXPECT_EQ(count_object_rows(full), 7);
  scene.push_back(scene.back());
  EXPECT_THROW(make_observation(Pose{}, scene), std::invalid_argument);
}

TEST(Observation, RowAccessChecksBounds) {
  const Observation observation = make_observation(Pose{}, reference_scene());
  EXPECT_THROW(object_state_at(observation, 8), std::out_of_range);
  EXPECT_THROW(object_state_at(observation, -1), std::out_of_range);
}

}  // namespace
}  // namespace stap
