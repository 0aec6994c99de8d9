// The executive's solve_v2 over DDS with sim_server, planner_server (skills in-process, the shipped models)
// and task_planner_server: a TAMP problem gives one candidate per skeleton with its predicted success and the
// best one chosen; a goal over a task's scene is solved and executed; greedy plans only the first skeleton;
// bad PDDL, an unknown object and the perception source without a perception_server are refused; an
// unsolvable goal is NOT_FOUND with SOLVE_STATUS_NO_SKELETON. Domains 128-129 belong to this file.

#include <gtest/gtest.h>

#include <algorithm>

#include "executive/executive.hpp"
#include "planner_server/planner_server.hpp"
#include "sim_server/sim_server.hpp"
#include "stap_dds/service_client.hpp"
#include "stap_dds/testing.hpp"
#include "task_planner_server/task_planner_server.hpp"

namespace executive {
namespace {

using namespace std::chrono_literals;
namespace msg = stap::msg;
using SolveClient = stap::dds::ServiceClient<msg::SolveRequestV2PubSubType, msg::SolveReplyV2PubSubType>;
using stap::dds::testing::make_component;

struct Graph {
  explicit Graph(int domain)
      : sim(make_component<sim_server::SimServer>("sim", domain)),
        planner(make_component<planner_server::PlannerServer>("planner", domain)),
        task_planner(make_component<task_planner_server::TaskPlannerServer>("task_planner", domain)),
        exec(make_component<Executive>("executive", domain)) {
    planner->set_parameters({{"library_directory", YAML::Load(STAP_SOURCE_MODELS_DIR)}});
    sim->bring_up();
    planner->bring_up();
    task_planner->bring_up();
    exec->bring_up();
    participant = stap::dds::testing::client_participant(domain);
  }
  ~Graph() {
    exec->shut_down();
    task_planner->shut_down();
    planner->shut_down();
    sim->shut_down();
  }
  std::unique_ptr<sim_server::SimServer> sim;
  std::unique_ptr<planner_server::PlannerServer> planner;
  std::unique_ptr<task_planner_server::TaskPlannerServer> task_planner;
  std::unique_ptr<Executive> exec;
  std::shared_ptr<stap::dds::Participant> participant;
};

bool has(const msg::SymbolicState& s, const std::string& atom) {
  return std::find(s.atoms().begin(), s.atoms().end(), atom) != s.atoms().end();
}

TEST(ExecutiveGoal, TampProblemPlansEveryCandidateAndTheBestWins) {
  Graph graph(128);
  SolveClient solve(graph.participant, "executive/solve_v2");
  int out_of_reach = 0;
  for (std::uint64_t seed = 0; seed < 6 && out_of_reach == 0; ++seed) {
    msg::SolveRequestV2 request;
    request.problem("hook_reach_tamp");
    request.seed(seed);
    request.plan_only(true);
    request.sample_budget(2000);
    const auto reply = solve.call(request, {120s, 1s});
    ASSERT_EQ(reply.status().code(), msg::STATUS_OK) << reply.status().message();
    EXPECT_EQ(reply.solve_status(), msg::SOLVE_STATUS_PLANNED);
    EXPECT_EQ(reply.goal(), "(inhand red_box)");
    EXPECT_EQ(reply.domain(), "hook_reach");
    const bool reach = has(reply.initial_symbolic_state(), "(inworkspace red_box)");
    out_of_reach += !reach;
    ASSERT_EQ(reply.candidates().size(), reach ? 1u : 2u) << seed;
    ASSERT_GE(reply.chosen(), 0);
    double best = -1;
    int chosen = 0;
    for (const auto& c : reply.candidates()) {
      EXPECT_GE(c.predicted_success(), 0.0);
      EXPECT_LE(c.predicted_success(), 1.0);
      EXPECT_EQ(c.plan().size(), c.skeleton().steps().size());
      EXPECT_EQ(c.skeleton().states().size(), c.skeleton().steps().size());
      best = std::max(best, c.predicted_success());
      chosen += c.chosen();
    }
    EXPECT_EQ(chosen, 1);
    const auto& winner = reply.candidates()[static_cast<std::size_t>(reply.chosen())];
    EXPECT_TRUE(winner.chosen());
    EXPECT_EQ(winner.predicted_success(), best);
    EXPECT_EQ(reply.first_plan().plan().size(), winner.skeleton().steps().size());
    EXPECT_GT(reply.planning_time_s(), 0.0);
    EXPECT_FALSE(reply.executed());
  }
  EXPECT_GT(out_of_reach, 0) << "some seed puts the box out of reach";

  // Greedy: the first skeleton only.
  msg::SolveRequestV2 request;
  request.problem("constrained_packing_tamp");
  request.method("greedy");
  request.plan_only(true);
  const auto greedy = solve.call(request, {120s, 1s});
  ASSERT_EQ(greedy.status().code(), msg::STATUS_OK) << greedy.status().message();
  EXPECT_EQ(greedy.candidates().size(), 1u);
  EXPECT_EQ(greedy.chosen(), 0);
}

TEST(ExecutiveGoal, GoalOverATaskSceneIsExecutedAndBadGoalsAreRefused) {
  Graph graph(129);
  SolveClient solve(graph.participant, "executive/solve_v2");
  msg::SolveRequestV2 request;
  request.task("hook_reach_1");
  request.goal("(inhand hook)");
  request.max_skeletons(1);  // the shortest; longer ones (put the hook on the rack, pick it again) follow
  request.sample_budget(2000);
  auto reply = solve.call(request, {180s, 1s});
  ASSERT_EQ(reply.status().code(), msg::STATUS_OK) << reply.status().message();
  EXPECT_EQ(reply.domain(), "table");
  ASSERT_EQ(reply.candidates().size(), 1u);
  EXPECT_EQ(reply.candidates()[0].skeleton().steps()[0].skill(), "pick");
  EXPECT_TRUE(reply.executed());
  ASSERT_EQ(reply.steps().size(), 1u);
  EXPECT_EQ(reply.solve_status(), reply.success() ? msg::SOLVE_STATUS_SUCCEEDED : msg::SOLVE_STATUS_FAILED);

  // Over the world as it is now, with no task: the state comes from sim_server. A goal that holds already
  // (when the pick succeeded) is done without planning; another goal is planned.
  request.task("");
  reply = solve.call(request, {180s, 1s});
  ASSERT_EQ(reply.status().code(), msg::STATUS_OK) << reply.status().message();
  if (has(reply.initial_symbolic_state(), "(inhand hook)")) {
    EXPECT_EQ(reply.solve_status(), msg::SOLVE_STATUS_SUCCEEDED);
    ASSERT_EQ(reply.candidates().size(), 1u);
    EXPECT_TRUE(reply.candidates()[0].skeleton().steps().empty());
    EXPECT_TRUE(reply.success());
    EXPECT_FALSE(reply.executed());
  }
  request.goal("(on hook rack)");
  request.plan_only(true);
  reply = solve.call(request, {180s, 1s});
  ASSERT_EQ(reply.status().code(), msg::STATUS_OK) << reply.status().message();
  EXPECT_EQ(reply.solve_status(), msg::SOLVE_STATUS_PLANNED);
  ASSERT_EQ(reply.candidates().size(), 1u);

  struct Case {
    std::string goal;
    msg::StatusCode code;
    const char* message;
  };
  for (const Case& c : std::vector<Case>{
           {"(inhand", msg::STATUS_INVALID_ARGUMENT, "<goal over the scene>:"},
           {"(inhand purple_box)", msg::STATUS_INVALID_ARGUMENT, "purple_box"},
           {"(and (inhand hook) (inhand blue_box))", msg::STATUS_NOT_FOUND, "no skeleton of at most 4 actions"}}) {
    request = {};
    request.task("hook_reach_1");
    request.goal(c.goal);
    reply = solve.call(request, {120s, 1s});
    EXPECT_EQ(reply.status().code(), c.code) << c.goal << ": " << reply.status().message();
    EXPECT_NE(reply.status().message().find(c.message), std::string::npos) << c.goal << ": " << reply.status().message();
    EXPECT_TRUE(reply.candidates().empty());
    EXPECT_EQ(reply.solve_status(),
              c.code == msg::STATUS_NOT_FOUND ? msg::SOLVE_STATUS_NO_SKELETON : msg::SOLVE_STATUS_REFUSED);
  }
  request = {};
  request.problem("hook_reach_tamp");
  request.initial_state_source(msg::INITIAL_STATE_PERCEPTION);  // no perception_server in this graph
  reply = solve.call(request, {60s, 1s});
  EXPECT_EQ(reply.status().code(), msg::STATUS_FAILED_PRECONDITION) << reply.status().message();
  EXPECT_NE(reply.status().message().find("no perception_server 'perception'"), std::string::npos)
      << reply.status().message();
  request.initial_state_source(msg::INITIAL_STATE_SIMULATOR);
  request.problem("no_such_problem");
  reply = solve.call(request, {60s, 1s});
  EXPECT_EQ(reply.status().code(), msg::STATUS_INVALID_ARGUMENT);
  EXPECT_NE(reply.status().message().find("hook_reach_tamp"), std::string::npos) << "names the problems";
}

}  // namespace
}  // namespace executive
