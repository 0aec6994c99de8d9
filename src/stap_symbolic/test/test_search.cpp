#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "stap_symbolic/search.hpp"
#include "test_data.hpp"

namespace stap::symbolic {
namespace {

using testing::data;
using testing::load_instance;
using testing::plan_key;

/// expected/optimal_lengths.txt: "instance length" lines computed once with Fast Downward (PROVENANCE.md).
std::vector<std::pair<std::string, std::size_t>> optimal_lengths() {
  std::ifstream in(data("expected/optimal_lengths.txt"));
  std::vector<std::pair<std::string, std::size_t>> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    std::string instance;
    std::size_t length = 0;
    s >> instance >> length;
    out.emplace_back(instance, length);
  }
  return out;
}

TEST(Search, ExpectedDataCoverEveryDomain) {
  auto lengths = optimal_lengths();
  EXPECT_EQ(lengths.size(), 21u);
}

TEST(Search, BlindAStarMatchesEveryOptimalLengthOfFastDownward) {
  for (const auto& [instance, length] : optimal_lengths()) {
    GroundTask t = load_instance(instance);
    SearchResult r = astar(t, {Heuristic::Blind, 0, 0});
    ASSERT_EQ(r.status, SearchStatus::Found) << instance;
    EXPECT_EQ(r.plan.size(), length) << instance << ": " << plan_key(t, r.plan);
    EXPECT_TRUE(validate(t, r.plan).valid) << instance;
  }
}

TEST(Search, AddHeuristicSearchReturnsValidPlans) {
  for (const auto& [instance, length] : optimal_lengths()) {
    GroundTask t = load_instance(instance);
    SearchResult blind = astar(t, {Heuristic::Blind, 0, 0});
    SearchResult r = astar(t, {Heuristic::Add, 0, 0});
    ASSERT_EQ(r.status, SearchStatus::Found) << instance;
    ValidationResult v = validate(t, r.plan);
    EXPECT_TRUE(v.valid) << instance << ": " << v.message;
    EXPECT_GE(r.plan.size(), length) << instance;
    EXPECT_LE(r.expanded, blind.expanded) << instance << ": h_add should not expand more than blind search here";
  }
}

TEST(Search, AddHeuristicValues) {
  GroundTask t = load_instance("hook_reach/p01");
  EXPECT_EQ(add_heuristic(t, t.initial), 1);  // pick(red_box, table)
  GroundTask g = load_instance("gripper/p01");
  // Each ball: pick (1) then drop, which also needs the robot in roomb (1): 1 + 1 + 1 = 3; two balls: 6.
  EXPECT_EQ(add_heuristic(g, g.initial), 6);
}

TEST(Search, UnsolvableAndLimits) {
  const char* domain = R"((define (domain d) (:predicates (p) (q) (r))
    (:action a :parameters () :precondition (p) :effect (q))
    (:action b :parameters () :precondition (q) :effect (and (not (q)) (p)))))";
  GroundTask t = testing::ground_text(domain, "(define (problem x) (:domain d) (:init (p)) (:goal (r)))");
  EXPECT_EQ(astar(t, {Heuristic::Blind, 0, 0}).status, SearchStatus::Unsolvable);
  EXPECT_EQ(astar(t, {Heuristic::Add, 0, 0}).status, SearchStatus::Unsolvable);
  EXPECT_EQ(add_heuristic(t, t.initial), -1);
  GroundTask big = load_instance("logistics/p02");
  EXPECT_EQ(astar(big, {Heuristic::Blind, 0, 10}).status, SearchStatus::ExpansionLimit);
}

TEST(Validator, NamesTheFirstFailingPrecondition) {
  GroundTask t = load_instance("hook_reach/p01");
  ValidationResult r = validate(t, parse_plan("pick(hook, table)\npull(red_box, table)\n"));
  // pull(red_box, table): table is not movable.
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.failed_step, 1);
  EXPECT_EQ(r.message, "step 2 pull(red_box, table): argument 2 'table' is not of type 'movable'");

  r = validate(t, parse_plan("pull(red_box, hook)\n"));
  EXPECT_EQ(r.message, "step 1 pull(red_box, hook): precondition (inhand hook) is false");

  r = validate(t, parse_plan("(pick hook table)\n(pick red_box table)\n"));
  EXPECT_EQ(r.failed_step, 1);
  EXPECT_EQ(r.message, "step 2 pick(red_box, table): precondition (not (inhand hook)) is false");

  r = validate(t, parse_plan("place(hook, hook)\n"));
  EXPECT_EQ(r.message, "step 1 place(hook, hook): precondition (not (= hook hook)) is false");

  r = validate(t, parse_plan("pick(hook, table)\n"));
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.failed_step, -1);
  EXPECT_EQ(r.message, "after 1 step(s) the goal is not reached: (inhand red_box) is false");

  r = validate(t, parse_plan("1: pick(hook, table)\n2: pull(red_box, hook)\n3: place(hook, table)\n4: pick(red_box, table)\n; cost = 4\n"));
  EXPECT_TRUE(r.valid) << r.message;
}

TEST(Validator, BadPlansAreFormatErrors) {
  GroundTask t = load_instance("hook_reach/p01");
  EXPECT_THROW(validate(t, parse_plan("jump(hook)\n")), PlanFormatError);
  EXPECT_THROW(validate(t, parse_plan("pick(hook)\n")), PlanFormatError);
  EXPECT_THROW(validate(t, parse_plan("pick(hook, floor)\n")), PlanFormatError);
  try {
    parse_plan("pick(hook, table)\npick hook table\n", "plan.txt");
    FAIL();
  } catch (const PlanFormatError& e) {
    EXPECT_STREQ(e.what(), "plan.txt:2: expected 'action(object, ...)' or '(action object ...)', found 'pick hook table'");
  }
}

TEST(Validator, QuantifiedGoalsExplainTheirWitness) {
  GroundTask t = load_instance("briefcase/p02");
  ValidationResult r = validate(t, parse_plan("put-in(dictionary, home)\nmove(home, office)\nput-in(paycheck, office)\nmove(office, school)\n"));
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.message, "after 4 step(s) the goal is not reached: (not (in paycheck)) is false");
}

}  // namespace
}  // namespace stap::symbolic
