// task_planner_server over DDS: enumerate by name, bad PDDL answered INVALID_ARGUMENT with the parser's
// message, an unsolvable goal answered NOT_FOUND, and it keeps serving. Domains 130-131 belong to this file.

#include <gtest/gtest.h>

#include "stap_dds/service_client.hpp"
#include "stap_dds/testing.hpp"
#include "task_planner_server/task_planner_server.hpp"

namespace task_planner_server {
namespace {

using namespace std::chrono_literals;
namespace msg = stap::msg;
using Client = stap::dds::ServiceClient<msg::EnumerateRequestPubSubType, msg::EnumerateReplyPubSubType>;

TEST(TaskPlannerServer, EnumeratesAndAnswersBadPddlAndUnsolvableGoals) {
  auto server = stap::dds::testing::make_component<TaskPlannerServer>("task_planner", 130);
  server->bring_up();
  Client client(stap::dds::testing::client_participant(130), "task_planner/enumerate");

  msg::EnumerateRequest request;
  request.problem("hook_reach_tamp");
  msg::EnumerateReply reply = client.call(request, {20s, 1s});
  ASSERT_EQ(reply.status().code(), msg::STATUS_OK) << reply.status().message();
  EXPECT_EQ(reply.skeletons().size(), 2u);

  request = {};
  request.domain("hook_reach");
  request.problem_text("(define (problem p) (:domain hook_reach) (:objects b - box) (:init (on b table)) (:goal (inhand c)))");
  reply = client.call(request, {20s, 1s});
  EXPECT_EQ(reply.status().code(), msg::STATUS_INVALID_ARGUMENT);
  EXPECT_NE(reply.status().message().find("<problem_text>:1:"), std::string::npos) << reply.status().message();
  EXPECT_NE(reply.status().message().find("'c'"), std::string::npos) << reply.status().message();

  request.problem_text("(define (problem p) (:domain hook_reach) (:objects b - box) (:init (on b table)) (:goal (on b b)))");
  reply = client.call(request, {20s, 1s});
  EXPECT_EQ(reply.status().code(), msg::STATUS_NOT_FOUND) << reply.status().message();
  EXPECT_TRUE(reply.skeletons().empty());

  request = {};
  request.problem("constrained_packing_tamp");
  reply = client.call(request, {20s, 1s});
  EXPECT_EQ(reply.status().code(), msg::STATUS_OK) << "still serving: " << reply.status().message();
  EXPECT_EQ(reply.skeletons().size(), 7u);
  server->shut_down();
}

}  // namespace
}  // namespace task_planner_server
