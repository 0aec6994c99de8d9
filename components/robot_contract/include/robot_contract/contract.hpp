#pragma once

/// @file
/// The robot contract: what the executive relies on from the server that executes primitives, as an
/// abstract gtest suite. sim_server passes it, the scripted fake robot passes it, and a real arm's server
/// passes it before it replaces either (then the executive does not change). The services, under the
/// server's name, are sim_server's:
///   get_world_state    the current snapshot; FAILED_PRECONDITION before the first world
///   set_world_state    the world as given (observation_only: the arm at home, nothing in hand)
///   execute_primitive  reward 0 or 1; failure_reason "" exactly when the reward is 1, otherwise one of
///                      stap_sim's FailureReason names (not_holding, already_holding, collision, ...); the new
///                      snapshot, also latched on rt/stap/<name>/world_state
/// and bad input (an unknown skill or object, a wrong arity, an action off [-1, 1] or NaN, a NaN in a state)
/// is INVALID_ARGUMENT with a message naming it, leaving the world as it was.
///
/// Use: a backend struct with
///     static std::unique_ptr<stap::dds::Component> make(const std::string& name, int domain);  // not yet up
///     static constexpr int kFirstDomain = ...;  // kContractDomains ids from here belong to this backend
/// then
///     INSTANTIATE_TYPED_TEST_SUITE_P(MyArm, RobotContract, ::testing::Types<MyArmBackend>);

#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cmath>
#include <memory>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "sim_server/conversions.hpp"
#include "stap_dds/component.hpp"
#include "stap_dds/service_client.hpp"
#include "stap_dds/testing.hpp"
#include "stap_interfaces/msg/SimulatorPubSubTypes.h"
#include "stap_interfaces/msg/WorldPubSubTypes.h"
#include "stap_sim/heuristics.hpp"
#include "stap_sim/primitive.hpp"
#include "stap_sim/scene.hpp"

namespace robot_contract {

/// DDS domains each backend needs (one per test of the suite).
inline constexpr int kContractDomains = 6;

/// Every name execute_primitive may give as failure_reason.
inline std::set<std::string> failure_reason_names() {
  std::set<std::string> names;
  for (int r = static_cast<int>(stap::sim::FailureReason::kNotHolding);
       r <= static_cast<int>(stap::sim::FailureReason::kPhysicsError); ++r) {
    names.insert(stap::sim::to_string(static_cast<stap::sim::FailureReason>(r)));
  }
  return names;
}

template <class Backend>
class RobotContract : public ::testing::Test {
 protected:
  using Msg = stap::msg::WorldSnapshot;

  /// Starts the backend on the domain of test `index` of the suite.
  void start(int index) {
    ASSERT_LT(index, kContractDomains);
    const int domain = Backend::kFirstDomain + index;
    server_ = Backend::make("robot", domain);
    server_->bring_up();
    client_ = stap::dds::testing::client_participant(domain);
  }
  void TearDown() override {
    if (server_) server_->shut_down();
  }

  template <class RequestPubSub, class ReplyPubSub>
  typename ReplyPubSub::type call(const std::string& service, const typename RequestPubSub::type& request) {
    using namespace std::chrono_literals;
    stap::dds::ServiceClient<RequestPubSub, ReplyPubSub> client(client_, "robot/" + service);
    return client.call(request, {60s, 1s});
  }
  stap::msg::SetStateReply set_world(const stap::WorldSnapshot& snapshot, bool observation_only = false) {
    stap::msg::SetStateRequest request;
    request.snapshot(sim_server::to_message(snapshot));
    request.observation_only(observation_only);
    return call<stap::msg::SetStateRequestPubSubType, stap::msg::SetStateReplyPubSubType>("set_world_state", request);
  }
  stap::msg::GetStateReply get_world() {
    return call<stap::msg::GetStateRequestPubSubType, stap::msg::GetStateReplyPubSubType>("get_world_state", {});
  }
  stap::msg::ExecutePrimitiveReply execute(const std::string& skill, const std::vector<std::string>& arguments,
                                           const std::array<double, 4>& action) {
    stap::msg::ExecutePrimitiveRequest request;
    request.call().skill(skill);
    request.call().arguments(arguments);
    request.call().action(action);
    return call<stap::msg::ExecutePrimitiveRequestPubSubType, stap::msg::ExecutePrimitiveReplyPubSubType>(
        "execute_primitive", request);
  }
  /// A pick scene: the table and boxes in reach, the arm at home.
  static stap::WorldSnapshot scene() {
    std::mt19937_64 rng(3);
    stap::WorldSnapshot snapshot;
    snapshot.objects = stap::sim::pick_scene(rng);
    return snapshot;
  }
  /// The reply is one the executive can read: reward 0 or 1, a reason exactly with 0, a known reason.
  static void expect_well_formed(const stap::msg::ExecutePrimitiveReply& reply) {
    ASSERT_EQ(reply.status().code(), stap::msg::STATUS_OK) << reply.status().message();
    EXPECT_TRUE(reply.reward() == 0.0 || reply.reward() == 1.0) << reply.reward();
    EXPECT_EQ(reply.failure_reason().empty(), reply.reward() == 1.0) << reply.failure_reason();
    if (!reply.failure_reason().empty()) {
      EXPECT_EQ(failure_reason_names().count(reply.failure_reason()), 1u) << "unknown reason " << reply.failure_reason();
      EXPECT_FALSE(reply.failure_message().empty());
    }
  }

  std::unique_ptr<stap::dds::Component> server_;
  std::shared_ptr<stap::dds::Participant> client_;
};

TYPED_TEST_SUITE_P(RobotContract);

TYPED_TEST_P(RobotContract, NothingRunsBeforeTheFirstWorld) {
  this->start(0);
  EXPECT_EQ(this->get_world().status().code(), stap::msg::STATUS_FAILED_PRECONDITION);
  EXPECT_EQ(this->execute("pick", {"red_box", "table"}, {0, 0, 0, 0}).status().code(),
            stap::msg::STATUS_FAILED_PRECONDITION);
}

TYPED_TEST_P(RobotContract, TheWorldSetIsTheWorldRead) {
  this->start(1);
  const stap::WorldSnapshot snapshot = this->scene();
  const auto set = this->set_world(snapshot);
  ASSERT_EQ(set.status().code(), stap::msg::STATUS_OK) << set.status().message();
  const auto got = this->get_world();
  ASSERT_EQ(got.status().code(), stap::msg::STATUS_OK) << got.status().message();
  ASSERT_EQ(got.snapshot().state().objects().size(), snapshot.objects.size());
  for (std::size_t i = 0; i < snapshot.objects.size(); ++i) {
    const auto& o = got.snapshot().state().objects()[i];
    EXPECT_EQ(o.name(), snapshot.objects[i].name);
    EXPECT_NEAR(o.position().x(), snapshot.objects[i].state.pose.position.x(), 1e-6) << o.name();
    EXPECT_NEAR(o.position().y(), snapshot.objects[i].state.pose.position.y(), 1e-6) << o.name();
  }
  EXPECT_EQ(got.snapshot().held_object(), "");
}

TYPED_TEST_P(RobotContract, ObservationOnlyPutsTheArmHomeWithNothingInHand) {
  this->start(2);
  stap::WorldSnapshot snapshot = this->scene();
  snapshot.arm_joints = {0.3, 0.1, 0, -2.0, 0, 1.9, 0.2};
  const auto reply = this->set_world(snapshot, true);
  ASSERT_EQ(reply.status().code(), stap::msg::STATUS_OK) << reply.status().message();
  for (int j = 0; j < 7; ++j) EXPECT_DOUBLE_EQ(reply.snapshot().arm_joints()[j], stap::kHomeArmJoints[j]) << j;
  EXPECT_EQ(reply.snapshot().held_object(), "");
}

TYPED_TEST_P(RobotContract, BadCallsAreInvalidArgumentsAndLeaveTheWorld) {
  this->start(3);
  ASSERT_EQ(this->set_world(this->scene()).status().code(), stap::msg::STATUS_OK);
  const auto before = this->get_world().snapshot();
  struct Case {
    std::string skill;
    std::vector<std::string> arguments;
    std::array<double, 4> action;
    std::string words;
  };
  const std::vector<Case> cases = {
      {"fly", {"red_box", "table"}, {0, 0, 0, 0}, "fly"},
      {"pick", {"red_box"}, {0, 0, 0, 0}, "argument"},
      {"pick", {"unicorn", "table"}, {0, 0, 0, 0}, "unicorn"},
      {"pick", {"red_box", "red_box"}, {0, 0, 0, 0}, "twice"},
      {"pick", {"red_box", "table"}, {0, 0, 2.0, 0}, "action[2]"},
      {"pick", {"red_box", "table"}, {std::nan(""), 0, 0, 0}, "action[0]"},
  };
  for (const Case& c : cases) {
    const auto reply = this->execute(c.skill, c.arguments, c.action);
    EXPECT_EQ(reply.status().code(), stap::msg::STATUS_INVALID_ARGUMENT) << c.words;
    EXPECT_NE(reply.status().message().find(c.words), std::string::npos) << reply.status().message();
  }
  stap::msg::SetStateRequest bad;
  bad.snapshot(sim_server::to_message(this->scene()));
  bad.snapshot().state().objects()[1].box_size().x(std::nan(""));
  const auto rejected =
      this->template call<stap::msg::SetStateRequestPubSubType, stap::msg::SetStateReplyPubSubType>("set_world_state",
                                                                                                     bad);
  EXPECT_EQ(rejected.status().code(), stap::msg::STATUS_INVALID_ARGUMENT);
  const auto after = this->get_world().snapshot();
  EXPECT_EQ(after.state().objects(), before.state().objects()) << "rejected calls changed the world";
  EXPECT_EQ(after.held_object(), before.held_object());
}

TYPED_TEST_P(RobotContract, HandPreconditionsFailWithTheirReasons) {
  this->start(4);
  const stap::WorldSnapshot snapshot = this->scene();
  ASSERT_EQ(this->set_world(snapshot).status().code(), stap::msg::STATUS_OK);
  const std::string box = snapshot.objects[1].name;
  auto reply = this->execute("place", {box, "table"}, {0, 0, 0, 0});
  this->expect_well_formed(reply);
  EXPECT_EQ(reply.failure_reason(), "not_holding");

  std::mt19937_64 rng(0);
  const auto action = stap::sim::heuristic_action(stap::sim::Skill::kPick, snapshot, {box, "table"}, rng);
  reply = this->execute("pick", {box, "table"}, action);
  this->expect_well_formed(reply);
  ASSERT_EQ(reply.reward(), 1.0) << reply.failure_reason() << ": " << reply.failure_message();
  EXPECT_EQ(reply.snapshot().held_object(), box);
  reply = this->execute("pick", {snapshot.objects[2].name, "table"}, action);
  this->expect_well_formed(reply);
  EXPECT_EQ(reply.failure_reason(), "already_holding");
  EXPECT_EQ(reply.snapshot().held_object(), box) << "a failed pick keeps what is in hand";
}

TYPED_TEST_P(RobotContract, EveryExecutionIsLatchedOnTheWorldStateTopic) {
  using namespace std::chrono_literals;
  this->start(5);
  const stap::WorldSnapshot snapshot = this->scene();
  ASSERT_EQ(this->set_world(snapshot).status().code(), stap::msg::STATUS_OK);
  std::mt19937_64 rng(0);
  const std::string box = snapshot.objects[1].name;
  const auto action = stap::sim::heuristic_action(stap::sim::Skill::kPick, snapshot, {box, "table"}, rng);
  const auto reply = this->execute("pick", {box, "table"}, action);
  this->expect_well_formed(reply);
  EXPECT_EQ(this->get_world().snapshot(), reply.snapshot()) << "the reply's snapshot is the world";
  stap::dds::Subscription<stap::msg::WorldSnapshotPubSubType> late(this->client_, "rt/stap/robot/world_state",
                                                                   stap::dds::QosPreset::kLatchedState);
  ASSERT_TRUE(late.wait_for_samples(1, 10s));
  EXPECT_EQ(late.latest()->state().sequence_number(), reply.snapshot().state().sequence_number());
  EXPECT_GT(reply.snapshot().state().sequence_number(), 1u) << "set_world_state and execute both published";
}

REGISTER_TYPED_TEST_SUITE_P(RobotContract, NothingRunsBeforeTheFirstWorld, TheWorldSetIsTheWorldRead,
                            ObservationOnlyPutsTheArmHomeWithNothingInHand, BadCallsAreInvalidArgumentsAndLeaveTheWorld,
                            HandPreconditionsFailWithTheirReasons, EveryExecutionIsLatchedOnTheWorldStateTopic);

}  // namespace robot_contract
