// The executive over DDS with a sim_server and a planner_server (skills in-process, the shipped models):
// solves Hook Reach 1 with executed outcomes and PNG frames, answers bad requests with INVALID_ARGUMENT and
// keeps serving, refuses a request beyond its queue, and Cancel stops a running solve.
// Domains 125-129 belong to the executive's tests.

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <future>
#include <thread>

#include "executive/executive.hpp"
#include "planner_server/planner_server.hpp"
#include "sim_server/sim_server.hpp"
#include "stap_dds/names.hpp"
#include "stap_dds/service_client.hpp"
#include "stap_dds/subscription.hpp"
#include "stap_dds/testing.hpp"

namespace executive {
namespace {

using namespace std::chrono_literals;
namespace msg = stap::msg;
using SolveClient = stap::dds::ServiceClient<msg::SolveRequestPubSubType, msg::SolveReplyPubSubType>;
using CancelClient = stap::dds::ServiceClient<msg::CancelRequestPubSubType, msg::CancelReplyPubSubType>;

using stap::dds::testing::make_component;

// sim_server, planner_server and the executive, each with its own participant, as in the demo graph.
struct Graph {
  explicit Graph(int domain, int queue_capacity = 4)
      : sim(make_component<sim_server::SimServer>("sim", domain)),
        planner(make_component<planner_server::PlannerServer>("planner", domain)),
        exec(make_component<Executive>("executive", domain)) {
    planner->set_parameters({{"library_directory", YAML::Load(STAP_SOURCE_MODELS_DIR)}});
    exec->set_parameters({{"queue_capacity", YAML::Load(std::to_string(queue_capacity))}});
    sim->bring_up();
    planner->bring_up();
    exec->bring_up();
    participant = stap::dds::testing::client_participant(domain);
  }
  ~Graph() {
    exec->shut_down();
    planner->shut_down();
    sim->shut_down();
  }
  std::unique_ptr<sim_server::SimServer> sim;
  std::unique_ptr<planner_server::PlannerServer> planner;
  std::unique_ptr<Executive> exec;
  std::shared_ptr<stap::dds::Participant> participant;
};

msg::SolveRequest hook_reach(std::uint64_t seed = 0) {
  msg::SolveRequest request;
  request.task("hook_reach_1");
  request.seed(seed);
  return request;
}

TEST(Executive, SolvesHookReachAndReportsEveryStep) {
  Graph graph(125);
  SolveClient solve(graph.participant, "executive/solve");
  stap::dds::Subscription<msg::SolveReplyPubSubType> result(
      graph.participant, stap::dds::topic_name("executive/result"), stap::dds::QosPreset::kLatchedState);
  const std::string frames = ::testing::TempDir() + "/executive_frames";
  std::filesystem::remove_all(frames);
  msg::SolveRequest request = hook_reach();
  request.render_directory(frames);
  const auto reply = solve.call(request, {240s, 1s});
  ASSERT_EQ(reply.status().code(), msg::STATUS_OK) << reply.status().message();
  EXPECT_TRUE(reply.executed());
  EXPECT_EQ(reply.method(), "policy_cem");
  EXPECT_EQ(reply.preset(), "cpu");
  ASSERT_EQ(reply.first_plan().plan().size(), 4u);
  EXPECT_EQ(reply.first_plan().predicted_states().size(), 5u);
  ASSERT_GE(reply.steps().size(), 1u);
  ASSERT_LE(reply.steps().size(), 4u);
  EXPECT_EQ(reply.steps()[0].call().skill(), "pick");
  for (std::size_t t = 0; t < reply.steps().size(); ++t) {
    const auto& s = reply.steps()[t];
    EXPECT_GE(s.predicted_q(), 0.0);
    EXPECT_LE(s.predicted_q(), 1.0);
    // Every step before the last succeeded; a failed one says why.
    if (t + 1 < reply.steps().size()) {
      EXPECT_EQ(s.reward(), 1.0);
    }
    if (s.reward() < 0.5) {
      EXPECT_FALSE(s.failure_reason().empty());
    }
  }
  EXPECT_EQ(reply.success(), reply.steps().size() == 4u && reply.steps()[3].reward() == 1.0);
  EXPECT_GT(reply.planning_time_s(), 0.0);
  // The start, one frame per executed step, the overview.
  ASSERT_EQ(reply.frames().size(), reply.steps().size() + 2);
  for (const auto& f : reply.frames()) EXPECT_TRUE(std::filesystem::exists(f)) << f;
  ASSERT_TRUE(result.wait_for_samples(1, 10s));
  EXPECT_EQ(result.latest()->header().sequence_number(), reply.header().sequence_number());

  // Plan only: nothing executes.
  request = hook_reach(1);
  request.plan_only(true);
  request.sample_budget(3000);
  const auto planned = solve.call(request, {120s, 1s});
  ASSERT_EQ(planned.status().code(), msg::STATUS_OK) << planned.status().message();
  EXPECT_FALSE(planned.executed());
  EXPECT_TRUE(planned.steps().empty());
  EXPECT_EQ(planned.first_plan().plan().size(), 4u);
}

TEST(Executive, AnswersBadRequestsWithInvalidArgumentAndKeepsServing) {
  Graph graph(126);
  SolveClient solve(graph.participant, "executive/solve");
  struct Case {
    const char* what;
    std::function<void(msg::SolveRequest&)> edit;
    const char* message;
  };
  auto skill = [](const char* name, std::vector<std::string> args) {
    msg::SkillCall c;
    c.skill(name);
    c.arguments(std::move(args));
    return c;
  };
  const std::vector<Case> cases = {
      {"unknown task", [](msg::SolveRequest& r) { r.task("hook_reach_9"); }, "hook_reach_9"},
      {"unknown method", [](msg::SolveRequest& r) { r.method("magic"); }, "magic"},
      {"oracle", [](msg::SolveRequest& r) { r.method("oracle"); }, "in-process only"},
      {"unknown preset", [](msg::SolveRequest& r) { r.preset("gpu"); }, "gpu"},
      {"budget out of range", [](msg::SolveRequest& r) { r.sample_budget(-1); }, "sample_budget"},
      {"timeout out of range", [](msg::SolveRequest& r) { r.timeout_s(1e9); }, "timeout_s"},
      {"nothing to solve", [](msg::SolveRequest& r) { r.task(""); }, "task or a skeleton"},
      {"unknown skill", [&](msg::SolveRequest& r) { r.skeleton({skill("throw", {"hook"})}); }, "throw"},
      {"wrong arity", [&](msg::SolveRequest& r) { r.skeleton({skill("pull", {"blue_box"})}); }, "arguments"},
      {"object not in the scene", [&](msg::SolveRequest& r) { r.skeleton({skill("pick", {"red_box", "table"})}); },
       "red_box"},
  };
  // The world before the bad requests: Hook Reach 1, seed 3 (the bad ones name seed 0).
  msg::SolveRequest setup = hook_reach(3);
  setup.plan_only(true);
  const auto before = solve.call(setup, {120s, 1s});
  ASSERT_EQ(before.status().code(), msg::STATUS_OK) << before.status().message();
  for (const Case& c : cases) {
    msg::SolveRequest request = hook_reach();
    c.edit(request);
    const auto reply = solve.call(request, {60s, 1s});
    EXPECT_EQ(reply.status().code(), msg::STATUS_INVALID_ARGUMENT) << c.what << ": " << reply.status().message();
    EXPECT_NE(reply.status().message().find(c.message), std::string::npos) << c.what << ": " << reply.status().message();
  }
  // A skeleton in sim_server's current scene is solved, plan only; no refused request moved that scene.
  msg::SolveRequest request;
  request.skeleton({skill("pick", {"hook", "table"})});
  request.plan_only(true);
  const auto reply = solve.call(request, {120s, 1s});
  ASSERT_EQ(reply.status().code(), msg::STATUS_OK) << reply.status().message();
  EXPECT_EQ(reply.first_plan().plan().size(), 1u);
  const auto& objects_before = before.initial_snapshot().state().objects();
  const auto& objects_after = reply.initial_snapshot().state().objects();
  ASSERT_EQ(objects_after.size(), objects_before.size());
  for (std::size_t i = 0; i < objects_before.size(); ++i) {
    EXPECT_EQ(objects_after[i].name(), objects_before[i].name());
    EXPECT_NEAR(objects_after[i].position().x(), objects_before[i].position().x(), 1e-9)
        << objects_before[i].name();
    EXPECT_NEAR(objects_after[i].position().y(), objects_before[i].position().y(), 1e-9)
        << objects_before[i].name();
  }
}

TEST(Executive, RefusesBeyondItsQueueAndCancelStopsARunningSolve) {
  Graph graph(127, /*queue_capacity=*/1);
  SolveClient solve(graph.participant, "executive/solve");
  SolveClient second(graph.participant, "executive/solve");
  SolveClient third(graph.participant, "executive/solve");
  CancelClient cancel(graph.participant, "executive/cancel");
  stap::dds::Subscription<msg::PlanProgressPubSubType> progress(
      graph.participant, stap::dds::topic_name("executive/progress"), stap::dds::QosPreset::kEvents);
  ASSERT_TRUE(cancel.wait_for_server(10s));
  ASSERT_TRUE(progress.wait_for_publishers(1, 10s));
  msg::SolveRequest request = hook_reach();
  request.preset("paper");  // minutes per plan on two cores
  request.timeout_s(300);
  const auto started = std::chrono::steady_clock::now();
  auto pending = std::async(std::launch::async, [&] { return solve.call(request, {300s, 1s}); });
  ASSERT_TRUE(progress.wait_for_samples(1, 60s)) << "no progress from the running solve";
  EXPECT_EQ(progress.latest()->client_id(), solve.client_id());
  // One request may wait behind the running one; the next is refused with a clear status, not lost.
  msg::SolveRequest cheap = hook_reach(2);
  cheap.plan_only(true);
  cheap.sample_budget(2000);
  auto queued = std::async(std::launch::async, [&] { return second.call(cheap, {300s, 1s}); });
  std::this_thread::sleep_for(500ms);
  const auto refused = third.call(cheap, {10s, 1s});
  EXPECT_EQ(refused.status().code(), msg::STATUS_UNAVAILABLE) << refused.status().message();
  EXPECT_NE(refused.status().message().find("waiting"), std::string::npos) << refused.status().message();
  const auto cancelled = cancel.call(msg::CancelRequest(), {10s, 1s});
  ASSERT_EQ(cancelled.status().code(), msg::STATUS_OK);
  EXPECT_TRUE(cancelled.was_running());
  const auto reply = pending.get();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  ASSERT_EQ(reply.status().code(), msg::STATUS_OK) << reply.status().message();
  EXPECT_TRUE(reply.cancelled());
  EXPECT_FALSE(reply.success());
  EXPECT_LT(seconds, 120.0);
  // The queued request runs once the cancelled one is done.
  const auto after = queued.get();
  EXPECT_EQ(after.status().code(), msg::STATUS_OK) << after.status().message();
  EXPECT_EQ(after.first_plan().plan().size(), 4u);
}

}  // namespace
}  // namespace executive
