#include <gtest/gtest.h>

#include <random>

#include "sim_server/conversions.hpp"
#include "sim_server/sim_server.hpp"
#include "stap_sim/heuristics.hpp"
#include "stap_sim/scene.hpp"

namespace sim_server {
namespace {

using namespace std::chrono_literals;
namespace msg = stap::msg;

// Domains 80-85 belong to this file (86-89 are system tests': faults, load, supervisor, kill during a solve).
class SimServerTest : public ::testing::Test {
 protected:
  void start(int domain) {
    stap::dds::ComponentOptions options;
    options.name = "sim";
    options.participant_options.domain_id = domain;
    server_ = std::make_unique<SimServer>(options);
    server_->bring_up();
    stap::dds::ParticipantOptions participant_options;
    participant_options.domain_id = domain;
    participant_options.name = "client";
    client_participant_ = std::make_shared<stap::dds::Participant>(participant_options);
  }

  template <class RequestPubSub, class ReplyPubSub>
  typename ReplyPubSub::type call(const std::string& service, typename RequestPubSub::type request) {
    stap::dds::ServiceClient<RequestPubSub, ReplyPubSub> client(client_participant_, "sim/" + service);
    return client.call(request, {30s, 1s});
  }

  msg::SetStateReply set_world(const stap::WorldSnapshot& snapshot) {
    msg::SetStateRequest request;
    request.snapshot(to_message(snapshot));
    return call<msg::SetStateRequestPubSubType, msg::SetStateReplyPubSubType>("set_world_state", request);
  }
  msg::ExecutePrimitiveReply execute(const std::string& skill, std::vector<std::string> arguments,
                                     std::array<double, 4> action) {
    msg::ExecutePrimitiveRequest request;
    request.call().skill(skill);
    request.call().arguments(arguments);
    request.call().action(action);
    return call<msg::ExecutePrimitiveRequestPubSubType, msg::ExecutePrimitiveReplyPubSubType>("execute_primitive",
                                                                                               request);
  }
  msg::WorldSnapshot world() {
    const auto reply = call<msg::GetStateRequestPubSubType, msg::GetStateReplyPubSubType>("get_world_state", {});
    EXPECT_EQ(reply.status().code(), msg::STATUS_OK) << reply.status().message();
    return reply.snapshot();
  }

  static stap::WorldSnapshot pick_snapshot() {
    std::mt19937_64 rng(3);
    stap::WorldSnapshot snapshot;
    snapshot.objects = stap::sim::pick_scene(rng);
    snapshot.arm_joints = {0, -0.5, 0, -2.28, 0, 1.78, 0};
    return snapshot;
  }

  std::unique_ptr<SimServer> server_;
  std::shared_ptr<stap::dds::Participant> client_participant_;
};

TEST_F(SimServerTest, SetStateThenExecuteAPick) {
  start(80);
  EXPECT_EQ(execute("pick", {"red_box", "table"}, {0, 0, 0, 0}).status().code(), msg::STATUS_FAILED_PRECONDITION)
      << "no world yet";
  const auto snapshot = pick_snapshot();
  const auto set = set_world(snapshot);
  ASSERT_EQ(set.status().code(), msg::STATUS_OK) << set.status().message();
  const std::string box = snapshot.objects[1].name;

  std::mt19937_64 rng(0);
  const auto action = stap::sim::heuristic_action(stap::sim::Skill::kPick, snapshot, {box, "table"}, rng);
  const auto reply = execute("pick", {box, "table"}, action);
  ASSERT_EQ(reply.status().code(), msg::STATUS_OK) << reply.status().message();
  EXPECT_DOUBLE_EQ(reply.reward(), 1.0) << reply.failure_reason() << ": " << reply.failure_message();
  EXPECT_EQ(reply.snapshot().held_object(), box);
  EXPECT_GT(reply.simulated_time_s(), 0.0);
  EXPECT_EQ(world().held_object(), box);
}

// Bad calls (INVALID_ARGUMENT, the world left as it was) are checked by the robot contract suite, which
// sim_server passes (components/robot_contract).

TEST_F(SimServerTest, ObservationOnlyPutsTheArmHome) {
  start(82);
  auto snapshot = pick_snapshot();
  snapshot.arm_joints = {0.3, 0.1, 0, -2.0, 0, 1.9, 0.2};
  msg::SetStateRequest request;
  request.snapshot(to_message(snapshot));
  request.observation_only(true);
  const auto reply = call<msg::SetStateRequestPubSubType, msg::SetStateReplyPubSubType>("set_world_state", request);
  ASSERT_EQ(reply.status().code(), msg::STATUS_OK) << reply.status().message();
  EXPECT_DOUBLE_EQ(reply.snapshot().arm_joints()[3], -2.28);
  EXPECT_EQ(reply.snapshot().held_object(), "");
}

TEST_F(SimServerTest, WorldStateTopicIsLatched) {
  start(83);
  ASSERT_EQ(set_world(pick_snapshot()).status().code(), msg::STATUS_OK);
  stap::dds::Subscription<msg::WorldSnapshotPubSubType> late(client_participant_, "rt/stap/sim/world_state",
                                                             stap::dds::QosPreset::kLatchedState);
  ASSERT_TRUE(late.wait_for_samples(1, 10s));
  EXPECT_EQ(late.latest()->state().objects().size(), pick_snapshot().objects.size());
}

TEST_F(SimServerTest, ResetGeneratesTheTaskScene) {
  start(84);
  msg::ResetRequest request;
  request.task("hook_reach_1");
  request.seed(3);
  const auto reply = call<msg::ResetRequestPubSubType, msg::ResetReplyPubSubType>("reset", request);
  ASSERT_EQ(reply.status().code(), msg::STATUS_OK) << reply.status().message();
  std::vector<std::string> names;
  for (const auto& object : reply.snapshot().state().objects()) names.push_back(object.name());
  EXPECT_EQ(names, (std::vector<std::string>{"table", "rack", "hook", "blue_box"}));
  // The same seed gives the same scene.
  const auto again = call<msg::ResetRequestPubSubType, msg::ResetReplyPubSubType>("reset", request);
  EXPECT_EQ(again.snapshot().state().objects(), reply.snapshot().state().objects());
  EXPECT_EQ(world().state().objects(), reply.snapshot().state().objects());

  msg::ResetRequest unknown;
  unknown.task("no_such_task");
  const auto rejected = call<msg::ResetRequestPubSubType, msg::ResetReplyPubSubType>("reset", unknown);
  EXPECT_EQ(rejected.status().code(), msg::STATUS_INVALID_ARGUMENT);
  EXPECT_NE(rejected.status().message().find("no_such_task"), std::string::npos) << rejected.status().message();
  msg::ResetRequest both = request;
  both.task_yaml("name: x");
  EXPECT_EQ((call<msg::ResetRequestPubSubType, msg::ResetReplyPubSubType>("reset", both).status().code()),
            msg::STATUS_INVALID_ARGUMENT);
  EXPECT_EQ(world().state().objects(), reply.snapshot().state().objects()) << "rejected resets changed the world";
}

}  // namespace
}  // namespace sim_server
