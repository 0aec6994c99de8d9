#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "sim_server/conversions.hpp"
#include "stap_core/errors.hpp"
#include "stap_sim/scene.hpp"

namespace sim_server {
namespace {

stap::WorldSnapshot canonical_snapshot() {
  std::mt19937_64 rng(1);
  stap::WorldSnapshot snapshot;
  snapshot.objects = stap::sim::pull_scene(rng);
  snapshot.arm_joints = {0, -0.5, 0, -2.28, 0, 1.78, 0};
  snapshot.held_object = "hook";
  snapshot.grasp_transform.position = {0.01, 0.02, 0.03};
  return snapshot;
}

std::string message_of(const stap::msg::WorldSnapshot& m) {
  try {
    from_message(m);
  } catch (const stap::InvalidArgumentError& e) {
    return e.what();
  }
  return "";
}

TEST(Conversions, SnapshotRoundTrip) {
  const stap::WorldSnapshot snapshot = canonical_snapshot();
  const stap::WorldSnapshot back = from_message(to_message(snapshot));
  ASSERT_EQ(back.objects.size(), snapshot.objects.size());
  for (std::size_t i = 0; i < snapshot.objects.size(); ++i) {
    EXPECT_EQ(back.objects[i].name, snapshot.objects[i].name);
    EXPECT_EQ(back.objects[i].kind, snapshot.objects[i].kind);
    EXPECT_TRUE(back.objects[i].state.pose.position.isApprox(snapshot.objects[i].state.pose.position));
    EXPECT_LT(back.objects[i].state.pose.orientation.angularDistance(snapshot.objects[i].state.pose.orientation), 1e-9);
  }
  EXPECT_EQ(back.held_object, "hook");
  EXPECT_EQ(back.arm_joints, snapshot.arm_joints);
}

TEST(Conversions, BadSnapshotsNameTheField) {
  auto m = to_message(canonical_snapshot());
  m.state().objects()[1].position().y(std::nan(""));
  EXPECT_NE(message_of(m).find("state.objects[1].position is not finite"), std::string::npos) << message_of(m);

  m = to_message(canonical_snapshot());
  m.state().objects()[0].kind("sofa");
  EXPECT_NE(message_of(m).find("'sofa'"), std::string::npos);

  m = to_message(canonical_snapshot());
  m.state().objects()[2].name(m.state().objects()[1].name());
  EXPECT_NE(message_of(m).find("appears twice"), std::string::npos);

  m = to_message(canonical_snapshot());
  m.held_object("ghost");
  EXPECT_NE(message_of(m).find("'ghost'"), std::string::npos);

  m = to_message(canonical_snapshot());
  while (m.state().objects().size() < 8) m.state().objects().push_back(m.state().objects()[1]);
  EXPECT_NE(message_of(m).find("at most 7"), std::string::npos);
}

TEST(Conversions, SkillCallValidation) {
  stap::msg::SkillCall call;
  call.skill("pick");
  call.arguments({"red_box", "table"});
  call.action({0.1, 0.2, -0.3, 1.0});
  const auto converted = from_message(call);
  EXPECT_EQ(converted.arguments[0], "red_box");
  EXPECT_DOUBLE_EQ(converted.action[3], 1.0);

  auto bad = call;
  bad.action()[2] = 1.5;
  EXPECT_THROW(from_message(bad), stap::InvalidArgumentError);
  bad = call;
  bad.action()[0] = std::nan("");
  EXPECT_THROW(from_message(bad), stap::InvalidArgumentError);
  bad = call;
  bad.arguments({"a", "b", "c", "d"});
  EXPECT_THROW(from_message(bad), stap::InvalidArgumentError);
  bad = call;
  bad.skill("");
  EXPECT_THROW(from_message(bad), stap::InvalidArgumentError);
}

}  // namespace
}  // namespace sim_server
