// The component over DDS: plan_transit answers, bad input gets INVALID_ARGUMENT and the server keeps serving,
// parameters are validated, and an inactive server refuses. Domains 100-109 belong to this file.

#include <gtest/gtest.h>

#include "motion_server/motion_server.hpp"
#include "request_builders.hpp"
#include "stap_core/errors.hpp"
#include "stap_dds/testing.hpp"

namespace motion_server {
namespace {

using namespace std::chrono_literals;
using namespace testing;
using Client = stap::dds::ServiceClient<msg::PlanTransitRequestPubSubType, msg::PlanTransitReplyPubSubType>;

std::shared_ptr<stap::dds::Participant> participant(int domain) {
  return stap::dds::testing::client_participant(domain);
}

std::unique_ptr<MotionServer> server(int domain, bool activate = true) {
  auto s = stap::dds::testing::make_component<MotionServer>("motion", domain);
  if (activate) s->bring_up();
  return s;
}

TEST(MotionServer, PlansTransitOverDds) {
  auto s = server(100);
  Client client(participant(100), "motion/plan_transit");
  const auto reply = client.call(wall_request(), {30s, 1s});
  ASSERT_EQ(reply.status().code(), msg::STATUS_OK) << reply.status().message();
  EXPECT_EQ(reply.outcome(), "solved") << reply.outcome_message();
  EXPECT_GE(reply.waypoints().size(), 3u);
  EXPECT_GT(reply.duration_s(), 0.0);
}

TEST(MotionServer, AnswersBadInputWithAnErrorAndKeepsServing) {
  auto s = server(101);
  Client client(participant(101), "motion/plan_transit");
  auto bad = wall_request();
  bad.start_joints({0.1, 0.2});
  auto reply = client.call(bad, {30s, 1s});
  EXPECT_EQ(reply.status().code(), msg::STATUS_INVALID_ARGUMENT);
  EXPECT_NE(reply.status().message().find("start_joints has 2 values"), std::string::npos) << reply.status().message();
  bad = wall_request();
  bad.goal_joints()[5] = 4.0;
  reply = client.call(bad, {30s, 1s});
  EXPECT_EQ(reply.status().code(), msg::STATUS_INVALID_ARGUMENT);
  EXPECT_NE(reply.status().message().find("goal_joints[5]"), std::string::npos) << reply.status().message();
  bad = wall_request();
  bad.goal_joints()[0] = std::nan("");
  reply = client.call(bad, {30s, 1s});
  EXPECT_EQ(reply.status().code(), msg::STATUS_INVALID_ARGUMENT);
  // Still serving.
  reply = client.call(wall_request(), {30s, 1s});
  ASSERT_EQ(reply.status().code(), msg::STATUS_OK) << reply.status().message();
  EXPECT_EQ(reply.outcome(), "solved");
  // An unsolvable query is an answer, not an error.
  auto far = wall_request();
  far.goal_kind(msg::TRANSIT_GOAL_POSE);
  far.goal_pose(pose_message(top_down(1.6, 0.0, 0.3)));
  reply = client.call(far, {30s, 1s});
  EXPECT_EQ(reply.status().code(), msg::STATUS_OK);
  EXPECT_EQ(reply.outcome(), "no_ik");
}

TEST(MotionServer, ValidatesParametersAndRefusesWhileInactive) {
  auto s = server(102, false);
  EXPECT_THROW(s->set_parameters({{"planner.planner", YAML::Load("FMT")}}), stap::ConfigError);
  EXPECT_THROW(s->set_parameters({{"safety_margin", YAML::Load("-1")}}), stap::ConfigError);
  EXPECT_NO_THROW(s->set_parameters({{"planner.planner", YAML::Load("PRM")}, {"planner.time_limit", YAML::Load("3")}}));
  bool found = false;
  for (const auto& d : s->describe_parameters()) {
    if (d.key == "planner.planner") {
      EXPECT_EQ(d.value, "PRM");
      found = true;
    }
  }
  EXPECT_TRUE(found);
  ASSERT_TRUE(s->change_state(stap::msg::TRANSITION_CONFIGURE).success);
  Client client(participant(102), "motion/plan_transit");
  const auto reply = client.call(wall_request(), {30s, 1s});
  // Configured, not yet active: still starting, so a retryable refusal.
  EXPECT_EQ(reply.status().code(), msg::STATUS_UNAVAILABLE) << reply.status().message();
  EXPECT_NE(reply.status().message().find("is starting"), std::string::npos) << reply.status().message();
  ASSERT_TRUE(s->change_state(stap::msg::TRANSITION_ACTIVATE).success);
  const auto served = client.call(wall_request(), {30s, 1s});
  ASSERT_EQ(served.status().code(), msg::STATUS_OK) << served.status().message();
  EXPECT_EQ(served.planner(), "PRM");
}

}  // namespace
}  // namespace motion_server
