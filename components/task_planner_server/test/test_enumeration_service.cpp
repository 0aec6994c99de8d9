// The enumerate service without DDS: skeletons by problem name, from PDDL text and for a goal over a scene,
// each with the symbolic state after every step; bad PDDL carries the parser's message; an unsolvable goal is
// NOT_FOUND with the search figures, never an empty success; limits are refused by name.

#include <gtest/gtest.h>

#include "sim_server/conversions.hpp"
#include "stap_core/errors.hpp"
#include "stap_sim/scene_generator.hpp"
#include "task_planner_server/enumeration_service.hpp"
#include "task_planner_server/pddl_files.hpp"

namespace task_planner_server {
namespace {

namespace msg = stap::msg;

std::vector<std::string> names(const msg::TaskSkeleton& s) {
  std::vector<std::string> out;
  for (const msg::SkillCall& c : s.steps()) {
    std::string n = c.skill() + "(";
    for (std::size_t i = 0; i < c.arguments().size(); ++i) n += (i ? ", " : "") + c.arguments()[i];
    out.push_back(n + ")");
  }
  return out;
}

bool has(const msg::SymbolicState& s, const std::string& atom) {
  return std::find(s.atoms().begin(), s.atoms().end(), atom) != s.atoms().end();
}

std::string error_of(const EnumerationService& service, const msg::EnumerateRequest& request) {
  try {
    service.enumerate(request);
  } catch (const std::invalid_argument& e) {  // InvalidArgumentError, NotFoundError: both INVALID_ARGUMENT
    return e.what();
  }
  return "no error";
}

TEST(EnumerationService, HookReachByNameGivesBothSkeletonsWithTheirStates) {
  const EnumerationService service({});
  msg::EnumerateRequest request;
  request.problem("hook_reach_tamp");
  const msg::EnumerateReply reply = service.enumerate(request);
  EXPECT_EQ(reply.status().code(), msg::STATUS_OK);
  EXPECT_EQ(reply.enumeration_status(), "exhausted");
  EXPECT_EQ(reply.domain_name(), "hook_reach");
  EXPECT_EQ(reply.problem_name(), "hook_reach_tamp");
  EXPECT_TRUE(has(reply.initial_state(), "(inworkspace hook)"));
  ASSERT_EQ(reply.skeletons().size(), 2u);
  EXPECT_EQ(names(reply.skeletons()[0]), (std::vector<std::string>{"pick(red_box, table)"}));
  EXPECT_EQ(names(reply.skeletons()[1]), (std::vector<std::string>{"pick(hook, table)", "pull(red_box, hook)",
                                                                   "place(hook, table)", "pick(red_box, table)"}));
  const auto& states = reply.skeletons()[1].states();
  ASSERT_EQ(states.size(), 4u);
  EXPECT_TRUE(has(states[0], "(inhand hook)"));
  EXPECT_TRUE(has(states[1], "(inworkspace red_box)"));
  EXPECT_TRUE(has(states[2], "(on hook table)"));
  EXPECT_TRUE(has(states[3], "(inhand red_box)"));
  EXPECT_FALSE(has(states[3], "(on red_box table)"));
  EXPECT_GT(reply.expanded(), 0u);

  request.problem("constrained_packing_tamp");
  EXPECT_EQ(service.enumerate(request).skeletons().size(), 7u);
  request.max_skeletons(3);
  const msg::EnumerateReply limited = service.enumerate(request);
  EXPECT_EQ(limited.skeletons().size(), 3u);
  EXPECT_EQ(limited.enumeration_status(), "limit");
}

TEST(EnumerationService, AGoalOverAGeneratedSceneReadsItsStateFromTheScene) {
  const TampProblem tamp = load_tamp_problem("hook_reach_tamp");
  stap::sim::SceneGenerator generator(tamp.scene);
  const EnumerationService service({});
  // Find one scene with the box in reach and one without: the hook skeleton exists only in the second.
  int seen[2] = {0, 0};
  for (std::uint64_t seed = 0; seed < 12 && (!seen[0] || !seen[1]); ++seed) {
    const auto scene = generator.generate(seed);
    msg::EnumerateRequest request;
    request.domain(tamp.domain);
    request.goal(tamp.goal);
    request.scene(sim_server::to_message(scene.snapshot));
    const msg::EnumerateReply reply = service.enumerate(request);
    ASSERT_EQ(reply.status().code(), msg::STATUS_OK) << reply.status().message();
    const bool reach = has(reply.initial_state(), "(inworkspace red_box)");
    EXPECT_EQ(reply.skeletons().size(), reach ? 1u : 2u) << seed;
    ++seen[reach];
  }
  EXPECT_TRUE(seen[0] && seen[1]);
}

TEST(EnumerationService, TextsBadPddlAndUnsolvableGoals) {
  const EnumerationService service({});
  msg::EnumerateRequest request;
  request.domain("hook_reach");
  request.problem_text("(define (problem p) (:domain hook_reach) (:objects b - box)\n"
                       "  (:init (on b table)) (:goal (inhand b)))");
  EXPECT_EQ(service.enumerate(request).skeletons().size(), 1u);

  // The parser's message, with the line and column.
  request.problem_text("(define (problem p) (:domain hook_reach) (:objects b - box)\n"
                       "  (:init (onn b table)) (:goal (inhand b)))");
  EXPECT_NE(error_of(service, request).find("<problem_text>:2:11: "), std::string::npos) << error_of(service, request);
  request.domain("");
  request.domain_text("(define (domain d) (:predicates (p)) (:action a :parameters () :precondition (q) :effect (p)))");
  EXPECT_NE(error_of(service, request).find("<domain_text>:1:"), std::string::npos) << error_of(service, request);

  // Two objects cannot both be in the hand: NOT_FOUND, with the figures.
  request = {};
  request.domain("table");
  request.problem_text("(define (problem p) (:domain table) (:objects h - tool b - box)\n"
                       "  (:init (on h table) (on b table)) (:goal (and (inhand h) (inhand b))))");
  const msg::EnumerateReply none = service.enumerate(request);
  EXPECT_EQ(none.status().code(), msg::STATUS_NOT_FOUND);
  EXPECT_NE(none.status().message().find("no skeleton of at most 4 actions reaches the goal"), std::string::npos);
  EXPECT_TRUE(none.skeletons().empty());
  EXPECT_EQ(none.enumeration_status(), "exhausted");
  EXPECT_GT(none.expanded(), 0u);
}

TEST(EnumerationService, RefusesBadRequestsByName) {
  const EnumerationService service({});
  msg::EnumerateRequest r;
  EXPECT_NE(error_of(service, r).find("exactly one of problem"), std::string::npos);
  r.problem("hook_reach_tamp");
  r.goal("(inhand red_box)");
  EXPECT_NE(error_of(service, r).find("exactly one of problem"), std::string::npos);
  r = {};
  r.goal("(inhand red_box)");
  EXPECT_NE(error_of(service, r).find("needs the scene"), std::string::npos);
  r = {};
  r.problem("hook_reach_9");
  EXPECT_NE(error_of(service, r).find("no PDDL file 'hook_reach_9'"), std::string::npos);
  r.problem("hook_reach_tamp");
  r.max_depth(99);
  EXPECT_NE(error_of(service, r).find("max_depth 99"), std::string::npos);
  r.max_depth(0);
  r.timeout_s(-1);
  EXPECT_NE(error_of(service, r).find("timeout_s"), std::string::npos);
  r.timeout_s(0);
  r.deadline_s(1e9);
  EXPECT_NE(error_of(service, r).find("deadline_s"), std::string::npos);
}

}  // namespace
}  // namespace task_planner_server
