#include "stap_core/object_state.hpp"

#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

namespace stap {
namespace {

TEST(ObjectState, FeatureLayoutIsTheReferenceOrder) {
  ObjectState state;
  state.pose.position = Eigen::Vector3d(0.5, -0.1, 0.05);
  state.pose.orientation = yaw_quaternion(0.3);
  state.box_size = Eigen::Vector3d(0.05, 0.06, 0.1);
  state.head_length = 0.2;
  state.handle_length = 0.38;
  state.handle_y = -1.0;
  const auto f = state.to_features();
  EXPECT_DOUBLE_EQ(f[0], 0.5);
  EXPECT_DOUBLE_EQ(f[1], -0.1);
  EXPECT_DOUBLE_EQ(f[2], 0.05);
  EXPECT_NEAR(f[3], 0.0, 1e-15);
  EXPECT_NEAR(f[4], 0.0, 1e-15);
  EXPECT_NEAR(f[5], 0.3, 1e-12);
  EXPECT_DOUBLE_EQ(f[6], 0.05);
  EXPECT_DOUBLE_EQ(f[7], 0.06);
  EXPECT_DOUBLE_EQ(f[8], 0.1);
  EXPECT_DOUBLE_EQ(f[9], 0.2);
  EXPECT_DOUBLE_EQ(f[10], 0.38);
  EXPECT_DOUBLE_EQ(f[11], -1.0);
  EXPECT_EQ(kStateDimension, 96);
}

TEST(ObjectState, FeatureRoundTrip) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal;
  for (int n = 0; n < 200; ++n) {
    ObjectState state;
    state.pose.position = Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
    state.pose.orientation = Eigen::Quaterniond(normal(rng), normal(rng), normal(rng), normal(rng)).normalized();
    state.box_size = Eigen::Vector3d(0.1, 0.2, 0.3);
    state.head_length = 0.2;
    state.handle_length = 0.38;
    state.handle_y = -1.0;
    const auto features = state.to_features();
    const ObjectState back = ObjectState::from_features(features.data());
    EXPECT_TRUE(approx_equal(state, back, 1e-12, 1e-9));
    const auto again = back.to_features();
    for (int f = 0; f < kObjectFeatures; ++f) EXPECT_NEAR(features[f], again[f], 1e-12);
  }
}

TEST(ObjectState, ShapedConstructors) {
  Pose pose;
  pose.position.x() = 0.44;
  const ObjectState rack = ObjectState::box_shaped(pose, {0.22, 0.32, 0.16});
  EXPECT_DOUBLE_EQ(rack.box_size.y(), 0.32);
  EXPECT_DOUBLE_EQ(rack.head_length, 0.0);
  const ObjectState hook = ObjectState::hook_shaped(pose, 0.2, 0.38, -1.0);
  EXPECT_TRUE(hook.box_size.isZero(0.0));
  EXPECT_DOUBLE_EQ(hook.handle_length, 0.38);
  EXPECT_DOUBLE_EQ(hook.pose.position.x(), 0.44);
}

TEST(ObjectKind, NamesRoundTrip) {
  for (ObjectKind kind : {ObjectKind::kTable, ObjectKind::kBox, ObjectKind::kHook, ObjectKind::kRack}) {
    EXPECT_EQ(parse_object_kind(to_string(kind)), kind);
    EXPECT_EQ(object_kind_from_string(to_string(kind)), kind);
  }
  EXPECT_STREQ(to_string(ObjectKind::kRack), "rack");
  EXPECT_FALSE(parse_object_kind("Box").has_value());
  EXPECT_FALSE(parse_object_kind("").has_value());
}

TEST(ObjectKind, UnknownNameThrowsWithTheChoices) {
  try {
    object_kind_from_string("shelf");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("shelf"), std::string::npos);
    EXPECT_NE(std::string(error.what()).find("hook"), std::string::npos);
  }
}

TEST(SceneObject, Equality) {
  SceneObject a{"red_box", ObjectKind::kBox, ObjectState::box_shaped(Pose{}, {0.05, 0.05, 0.118})};
  SceneObject b = a;
  EXPECT_EQ(a, b);
  b.state.pose.position.z() = 1e-9;
  EXPECT_NE(a, b);
  EXPECT_TRUE(approx_equal(a.state, b.state, 1e-6, 1e-6));
  b = a;
  b.name = "blue_box";
  EXPECT_NE(a, b);
}

}  // namespace
}  // namespace stap
