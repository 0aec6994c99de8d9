// The scripted fake robot's own behaviour: outcomes in script order, a bad script refused, the call checks.
// Domain 148 belongs to this file.
#include <gtest/gtest.h>

#include <random>

#include "robot_contract/scripted_robot.hpp"
#include "sim_server/conversions.hpp"
#include "stap_core/errors.hpp"
#include "stap_dds/service_client.hpp"
#include "stap_dds/testing.hpp"
#include "stap_sim/scene.hpp"

namespace robot_contract {
namespace {

using namespace std::chrono_literals;
namespace msg = stap::msg;

stap::WorldSnapshot hook_scene() {
  std::mt19937_64 rng(1);
  stap::WorldSnapshot snapshot;
  snapshot.objects = stap::sim::pull_scene(rng);  // table, hook, red_box
  return snapshot;
}

TEST(ScriptedRobot, OutcomesComeInScriptOrderAfterTheHandChecks) {
  auto robot = stap::dds::testing::make_component<ScriptedRobotServer>("robot", 148);
  robot->set_parameters({{"outcomes", YAML::Load("[collision, success]")}});
  robot->bring_up();
  auto participant = stap::dds::testing::client_participant(148);
  stap::dds::ServiceClient<msg::SetStateRequestPubSubType, msg::SetStateReplyPubSubType> set(participant,
                                                                                            "robot/set_world_state");
  stap::dds::ServiceClient<msg::ExecutePrimitiveRequestPubSubType, msg::ExecutePrimitiveReplyPubSubType> execute(
      participant, "robot/execute_primitive");
  msg::SetStateRequest state;
  state.snapshot(sim_server::to_message(hook_scene()));
  ASSERT_EQ(set.call(state, {10s, 1s}).status().code(), msg::STATUS_OK);

  auto run = [&](const std::string& skill, std::vector<std::string> arguments) {
    msg::ExecutePrimitiveRequest request;
    request.call().skill(skill);
    request.call().arguments(arguments);
    return execute.call(request, {10s, 1s});
  };
  msg::ExecutePrimitiveReply reply = run("pull", {"red_box", "hook"});
  EXPECT_EQ(reply.failure_reason(), "not_holding") << "the hand check does not use up the script";
  reply = run("pick", {"hook", "table"});
  EXPECT_EQ(reply.failure_reason(), "collision");
  EXPECT_NE(reply.failure_message().find("hook"), std::string::npos) << reply.failure_message();
  EXPECT_EQ(reply.snapshot().held_object(), "");
  reply = run("pick", {"hook", "table"});
  EXPECT_EQ(reply.reward(), 1.0);
  EXPECT_EQ(reply.snapshot().held_object(), "hook");
  reply = run("pull", {"red_box", "hook"});
  EXPECT_EQ(reply.failure_reason(), "collision") << "the script starts over";
  reply = run("pull", {"hook", "hook"});
  EXPECT_EQ(reply.status().code(), msg::STATUS_INVALID_ARGUMENT);
  EXPECT_NE(reply.status().message().find("twice"), std::string::npos) << reply.status().message();

  try {
    robot->set_parameters({{"outcomes", YAML::Load("[success, teleported]")}});
    FAIL() << "an unknown outcome was accepted";
  } catch (const stap::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("teleported"), std::string::npos) << e.what();
  }
  robot->shut_down();
}

TEST(ScriptedRobot, CallChecksNameTheCause) {
  const stap::WorldSnapshot world = hook_scene();
  auto message = [&](stap::sim::PrimitiveCall call) {
    try {
      check_call(call, world);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message({"pick", {"red_box", "table"}, {}}), "accepted");
  EXPECT_NE(message({"push", {"red_box", "table"}, {}}).find("must be a hook"), std::string::npos);
  EXPECT_NE(message({"pull", {"hook", "hook"}, {}}).find("twice"), std::string::npos);
  EXPECT_NE(message({"place", {"table", "red_box"}, {}}).find("table cannot"), std::string::npos);
  EXPECT_NE(message({"push", {"red_box", "hook", "table"}, {}}).find("rack"), std::string::npos);
  EXPECT_NE(message({"pick", {"ghost", "table"}, {}}).find("'ghost'"), std::string::npos);
  EXPECT_EQ(parse_outcome("grasp_failed"), stap::sim::FailureReason::kGraspFailed);
  EXPECT_FALSE(parse_outcome("none").has_value()) << "success is spelled success";
}

}  // namespace
}  // namespace robot_contract
