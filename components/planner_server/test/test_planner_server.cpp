// planner_server over DDS: plans Hook Reach 1 with the shipped models in-process and through skill_server,
// answers bad requests with INVALID_ARGUMENT and keeps serving, and Cancel stops a running plan, as does the
// departure of the plan's requester.
// Domains 120-124 belong to planner_server's tests.

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <future>
#include <limits>
#include <thread>

#include "planner_server/conversions.hpp"
#include "planner_server/planner_server.hpp"
#include "sim_server/conversions.hpp"
#include "skill_server/skill_server.hpp"
#include "stap_dds/names.hpp"
#include "stap_dds/publisher.hpp"
#include "stap_dds/service_client.hpp"
#include "stap_dds/subscription.hpp"
#include "stap_dds/testing.hpp"
#include "stap_sim/scene_generator.hpp"
#include "stap_sim/task_spec.hpp"

namespace planner_server {
namespace {

using namespace std::chrono_literals;
namespace msg = stap::msg;
using PlanClient = stap::dds::ServiceClient<msg::PlanRequestPubSubType, msg::PlanReplyPubSubType>;
using CancelClient = stap::dds::ServiceClient<msg::CancelRequestPubSubType, msg::CancelReplyPubSubType>;

std::shared_ptr<stap::dds::Participant> participant(int domain) {
  return stap::dds::testing::client_participant(domain);
}

std::unique_ptr<PlannerServer> planner(int domain, const std::string& skills = "in_process") {
  auto s = stap::dds::testing::make_component<PlannerServer>("planner", domain);
  s->set_parameters({{"library_directory", YAML::Load(STAP_SOURCE_MODELS_DIR)}, {"skills", YAML::Load(skills)}});
  return s;
}

// Hook Reach 1, seed 0: the generated scene and its skeleton as a PlanRequest.
msg::PlanRequest hook_reach_request() {
  static const stap::sim::GeneratedScene scene =
      stap::sim::SceneGenerator(stap::sim::load_task("hook_reach_1")).generate(0);
  msg::PlanRequest request;
  request.initial_snapshot(sim_server::to_message(scene.snapshot));
  for (const auto& step : scene.skeleton) {
    msg::SkillCall call;
    call.skill(stap::sim::to_string(step.skill));
    call.arguments(step.args);
    request.skeleton().push_back(call);
  }
  request.method("policy_cem");
  request.preset("cpu");
  request.seed(1);
  return request;
}

void expect_plan(const msg::PlanReply& reply) {
  ASSERT_EQ(reply.status().code(), msg::STATUS_OK) << reply.status().message();
  EXPECT_EQ(reply.plan_status(), "solved");
  ASSERT_EQ(reply.plan().size(), 4u);
  EXPECT_EQ(reply.plan()[1].skill(), "pull");
  for (const auto& call : reply.plan()) {
    for (double a : call.action()) EXPECT_LE(std::abs(a), 1.0);
  }
  EXPECT_EQ(reply.q_mean().size(), 4u);
  EXPECT_EQ(reply.q_std().size(), 4u);
  ASSERT_EQ(reply.predicted_states().size(), 5u);
  EXPECT_EQ(reply.predicted_states()[0].objects().size(), 4u);
  EXPECT_GE(reply.predicted_success(), 0.0);
  EXPECT_LE(reply.predicted_success(), 1.0);
  EXPECT_GT(reply.samples(), 0);
  EXPECT_GT(reply.planning_time_s(), 0.0);
}

TEST(PlannerServer, PlansInProcessAndPublishesProgress) {
  auto s = planner(120);
  s->bring_up();
  auto p = participant(120);
  stap::dds::Subscription<msg::PlanProgressPubSubType> progress(p, stap::dds::topic_name("planner/progress"),
                                                                stap::dds::QosPreset::kEvents);
  PlanClient client(p, "planner/plan");
  ASSERT_TRUE(progress.wait_for_publishers(1, 10s));
  const auto reply = client.call(hook_reach_request(), {120s, 1s});
  expect_plan(reply);
  EXPECT_TRUE(progress.wait_for_samples(1, 5s));
  ASSERT_TRUE(progress.latest().has_value());
  EXPECT_EQ(progress.latest()->client_id(), client.client_id());
  // A plan is a function of the request: the same seed gives the same actions.
  const auto again = client.call(hook_reach_request(), {120s, 1s});
  ASSERT_EQ(again.status().code(), msg::STATUS_OK);
  EXPECT_EQ(again.plan()[0].action(), reply.plan()[0].action());
}

TEST(PlannerServer, AnswersBadRequestsWithInvalidArgumentAndKeepsServing) {
  auto s = planner(121);
  s->bring_up();
  PlanClient client(participant(121), "planner/plan");
  struct Case {
    const char* what;
    std::function<void(msg::PlanRequest&)> edit;
    const char* message;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<Case> cases = {
      {"unknown method", [](msg::PlanRequest& r) { r.method("teleport_cem"); }, "teleport_cem"},
      {"oracle", [](msg::PlanRequest& r) { r.method("oracle"); }, "in-process only"},
      {"unknown preset", [](msg::PlanRequest& r) { r.preset("gpu"); }, "gpu"},
      {"unknown skill", [](msg::PlanRequest& r) { r.skeleton()[0].skill("throw"); }, "throw"},
      {"wrong arity", [](msg::PlanRequest& r) { r.skeleton()[1].arguments().pop_back(); }, "arguments"},
      {"object not in the state", [](msg::PlanRequest& r) { r.skeleton()[3].arguments()[0] = "red_box"; }, "red_box"},
      {"NaN in the state",
       [nan](msg::PlanRequest& r) { r.initial_snapshot().state().objects()[2].position().x(nan); }, "finite"},
      {"empty skeleton", [](msg::PlanRequest& r) { r.skeleton().clear(); }, "skeleton"},
      {"negative budget", [](msg::PlanRequest& r) { r.sample_budget(-5); }, "sample_budget"},
      {"NaN timeout", [nan](msg::PlanRequest& r) { r.timeout_s(nan); }, "timeout_s"},
      {"timeout too long", [](msg::PlanRequest& r) { r.timeout_s(1e6); }, "timeout_s"},
      {"no state", [](msg::PlanRequest& r) { r.initial_snapshot(msg::WorldSnapshot()); }, "no objects"},
      // Loaded without an uncertainty model: neither filter runs on a std it does not have.
      {"SCOD filter", [](msg::PlanRequest& r) { r.method("scod_policy_cem"); }, "the scod std"},
      {"ensemble filter", [](msg::PlanRequest& r) { r.method("ensemble_policy_cem"); }, "the ensemble std"},
  };
  for (const Case& c : cases) {
    msg::PlanRequest request = hook_reach_request();
    c.edit(request);
    const auto reply = client.call(request, {30s, 1s});
    EXPECT_EQ(reply.status().code(), msg::STATUS_INVALID_ARGUMENT) << c.what << ": " << reply.status().message();
    EXPECT_NE(reply.status().message().find(c.message), std::string::npos) << c.what << ": " << reply.status().message();
  }
  // A WorldState alone (arm at home) is a valid start too, and the server still serves.
  msg::PlanRequest request = hook_reach_request();
  request.initial_state(request.initial_snapshot().state());
  request.initial_snapshot(msg::WorldSnapshot());
  request.sample_budget(3000);
  const auto reply = client.call(request, {120s, 1s});
  ASSERT_EQ(reply.status().code(), msg::STATUS_OK) << reply.status().message();
  EXPECT_EQ(reply.plan().size(), 4u);
  EXPECT_EQ(reply.plan_status(), "time_limit");  // the sample budget stopped it
}

TEST(PlannerServer, CancelStopsARunningPlan) {
  auto s = planner(122);
  s->bring_up();
  auto p = participant(122);
  stap::dds::Subscription<msg::PlanProgressPubSubType> progress(p, stap::dds::topic_name("planner/progress"),
                                                                stap::dds::QosPreset::kEvents);
  PlanClient client(p, "planner/plan");
  CancelClient cancel(p, "planner/cancel");
  ASSERT_TRUE(cancel.wait_for_server(10s));
  const auto idle = cancel.call(msg::CancelRequest(), {10s, 1s});
  ASSERT_EQ(idle.status().code(), msg::STATUS_OK);
  EXPECT_FALSE(idle.was_running());
  msg::PlanRequest request = hook_reach_request();
  request.preset("paper");  // 160 000 samples per CEM iteration: minutes on two cores
  request.timeout_s(300);
  const auto started = std::chrono::steady_clock::now();
  auto pending = std::async(std::launch::async, [&] { return client.call(request, {300s, 1s}); });
  ASSERT_TRUE(progress.wait_for_samples(1, 60s)) << "no progress from the running plan";
  const auto cancelled = cancel.call(msg::CancelRequest(), {10s, 1s});
  ASSERT_EQ(cancelled.status().code(), msg::STATUS_OK);
  EXPECT_TRUE(cancelled.was_running());
  const auto reply = pending.get();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  ASSERT_EQ(reply.status().code(), msg::STATUS_OK) << reply.status().message();
  EXPECT_EQ(reply.plan_status(), "cancelled");
  EXPECT_LT(seconds, 120.0);
  // The server keeps serving after a cancelled plan.
  msg::PlanRequest small = hook_reach_request();
  small.sample_budget(2000);
  EXPECT_EQ(client.call(small, {120s, 1s}).status().code(), msg::STATUS_OK);
}

// The requester of a running plan dies (an executive killed mid-solve): the plan is cancelled at once instead of
// running out its budget for nobody, and the next request is served.
TEST(PlannerServer, PlanOfARequesterThatLeftIsCancelled) {
  auto s = planner(124);
  s->bring_up();
  auto observer = participant(124);
  stap::dds::Subscription<msg::PlanProgressPubSubType> progress(observer, stap::dds::topic_name("planner/progress"),
                                                                stap::dds::QosPreset::kEvents);
  PlanClient next_client(observer, "planner/plan");
  ASSERT_TRUE(next_client.wait_for_server(10s));
  {
    // A requester of its own participant, as another process would be; it goes away with this scope.
    auto requester = participant(124);
    stap::dds::Publisher<msg::PlanRequestPubSubType> requests(
        requester, stap::dds::request_topic_name("planner/plan"), stap::dds::QosPreset::kServices);
    stap::dds::Subscription<msg::PlanReplyPubSubType> replies(
        requester, stap::dds::reply_topic_name("planner/plan"), stap::dds::QosPreset::kServices);
    ASSERT_TRUE(requests.wait_for_subscribers(1, 10s));
    ASSERT_TRUE(replies.wait_for_publishers(1, 10s));
    msg::PlanRequest request = hook_reach_request();
    request.preset("paper");  // minutes on two cores
    request.timeout_s(300);
    request.header().client_id("dying-executive");
    request.header().sequence_number(1);
    ASSERT_TRUE(requests.publish(request));
    ASSERT_TRUE(progress.wait_for_samples(1, 60s)) << "no progress from the running plan";
  }
  const auto left = std::chrono::steady_clock::now();
  msg::PlanRequest small = hook_reach_request();
  small.sample_budget(2000);
  const auto reply = next_client.call(small, {120s, 1s});
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - left).count();
  EXPECT_EQ(reply.status().code(), msg::STATUS_OK) << reply.status().message();
  EXPECT_LT(seconds, 60.0) << "the abandoned plan was not cancelled";
}

TEST(PlannerServer, PlansThroughSkillServer) {
  skill_server::SkillServer skills(stap::dds::testing::component_options("skills", 123));
  // A max_batch below the CEM population (1000): the planner splits every iteration into several calls.
  skills.set_parameters({{"library_directory", YAML::Load(STAP_SOURCE_MODELS_DIR)}, {"max_batch", YAML::Load("400")}});
  skills.bring_up();
  auto s = planner(123, "skill_server");
  s->bring_up();
  PlanClient client(participant(123), "planner/plan");
  const auto reply = client.call(hook_reach_request(), {180s, 1s});
  expect_plan(reply);
  // Bad input is still caught before any rollout, with skill_server's signatures.
  msg::PlanRequest bad = hook_reach_request();
  bad.skeleton()[0].skill("throw");
  const auto refused = client.call(bad, {30s, 1s});
  EXPECT_EQ(refused.status().code(), msg::STATUS_INVALID_ARGUMENT);
  EXPECT_NE(refused.status().message().find("serves"), std::string::npos) << refused.status().message();
}

}  // namespace
}  // namespace planner_server
