#include <gtest/gtest.h>

#include "stap_symbolic/task.hpp"
#include "test_data.hpp"

namespace stap::symbolic {
namespace {

using testing::ground_text;
using testing::load_instance;

std::vector<std::string> action_names(const GroundTask& t) {
  std::vector<std::string> names;
  for (const GroundAction& a : t.actions) names.push_back(t.action_name(a));
  return names;
}

bool atom_true(const GroundTask& t, const State& s, const std::string& predicate, const std::vector<std::string>& objects) {
  GroundAtom atom{t.domain.predicate_index.at(predicate), {}};
  for (const std::string& o : objects) atom.objects.push_back(t.problem.object_index.at(o));
  return t.atom_holds(atom, s);
}

TEST(Grounding, HookReachActionsInDeclarationThenTupleOrderWithEqualityPruning) {
  GroundTask t = load_instance("hook_reach/p01");
  // Objects: table (constant), hook, red_box. No relevance pruning: pull stays although inworkspace is in
  // no precondition and not in the goal.
  EXPECT_EQ(action_names(t), (std::vector<std::string>{
                                 "pick(hook, table)", "pick(hook, hook)", "pick(hook, red_box)",
                                 "pick(red_box, table)", "pick(red_box, hook)", "pick(red_box, red_box)",
                                 "place(hook, table)", "place(hook, red_box)", "place(red_box, table)",
                                 "place(red_box, hook)", "pull(hook, red_box)", "pull(red_box, hook)"}));
}

TEST(Grounding, StaticPredicatesPruneAndDoNotTakeStateBits) {
  GroundTask t = load_instance("hanoi/p01");
  EXPECT_TRUE(t.static_predicate[static_cast<std::size_t>(t.domain.predicate_index.at("smaller"))]);
  for (const GroundAtom& a : t.atoms) EXPECT_NE(t.domain.predicates[static_cast<std::size_t>(a.predicate)].name, "smaller");
  // move(?disc ?from ?to) needs (smaller ?to ?disc): ?disc is a disc, ?to a peg or a larger disc.
  for (const GroundAction& a : t.actions) {
    EXPECT_TRUE(atom_true(t, t.initial, "smaller", {t.problem.objects[static_cast<std::size_t>(a.arguments[2])].name,
                                                    t.problem.objects[static_cast<std::size_t>(a.arguments[0])].name}))
        << t.action_name(a);
  }
  // ?from is any of the 6 objects; ?to: 5 for d1 (3 pegs, d2, d3), 4 for d2, 3 for d3.
  EXPECT_EQ(t.actions.size(), 6u * (5 + 4 + 3));
}

TEST(Grounding, StatesAreBitsetsOfFluentAtoms) {
  GroundTask t = load_instance("gripper/p01");
  EXPECT_EQ(t.words, static_cast<int>((t.atoms.size() + 63) / 64));
  EXPECT_TRUE(atom_true(t, t.initial, "at-robby", {"rooma"}));
  EXPECT_TRUE(atom_true(t, t.initial, "at", {"ball1", "rooma"}));
  EXPECT_FALSE(atom_true(t, t.initial, "at", {"ball1", "roomb"}));
  EXPECT_FALSE(t.is_goal(t.initial));
}

const char* kToggle = R"((define (domain toggle)
  (:requirements :strips :conditional-effects :negative-preconditions)
  (:predicates (p) (q))
  (:action delete-and-add :parameters () :effect (and (p) (not (p))))
  (:action flip :parameters () :effect (and (when (p) (not (p))) (when (not (p)) (p))))
  (:action copy :parameters () :effect (when (p) (q)))))";

TEST(Grounding, DeletesComeBeforeAddsAndConditionsSeeThePreState) {
  GroundTask t = ground_text(kToggle, "(define (problem t) (:domain toggle) (:init) (:goal (q)))");
  ASSERT_EQ(t.actions.size(), 3u);
  const int p = t.find_atom({0, {}}), q = t.find_atom({1, {}});
  State s = t.apply(t.actions[0], t.initial);
  EXPECT_TRUE(holds(s, p)) << "an atom both added and deleted ends up true";
  // flip reads the pre-state: from p it deletes p; the second `when` does not see the new state.
  State flipped = t.apply(t.actions[1], s);
  EXPECT_FALSE(holds(flipped, p));
  EXPECT_TRUE(holds(t.apply(t.actions[1], flipped), p));
  EXPECT_FALSE(holds(t.apply(t.actions[2], flipped), q));
  EXPECT_TRUE(holds(t.apply(t.actions[2], s), q));
}

TEST(Grounding, ForallWhenMovesTheBriefcaseContents) {
  GroundTask t = load_instance("briefcase/p01");
  State s = t.initial;
  auto run = [&](const std::string& name) {
    for (const GroundAction& a : t.actions) {
      if (t.action_name(a) != name) continue;
      ASSERT_TRUE(t.applicable(a, s)) << name;
      s = t.apply(a, s);
      return;
    }
    FAIL() << "no ground action " << name;
  };
  run("put-in(dictionary, home)");
  run("move(home, office)");
  EXPECT_TRUE(atom_true(t, s, "at", {"dictionary", "office"}));
  EXPECT_FALSE(atom_true(t, s, "at", {"dictionary", "home"}));
  EXPECT_TRUE(atom_true(t, s, "at", {"paycheck", "home"}));
  EXPECT_TRUE(atom_true(t, s, "at", {"briefcase", "office"}));
  EXPECT_TRUE(t.is_goal(s));
  // (not (= ?m ?l)) prunes move(home, home); (not (= ?x briefcase)) prunes put-in(briefcase, ...).
  for (const GroundAction& a : t.actions) {
    EXPECT_NE(t.action_name(a), "move(home, home)");
    EXPECT_NE(t.action_name(a), "put-in(briefcase, home)");
  }
}

TEST(Grounding, DisjunctionsQuantifiersAndImplicationsEvaluateCorrectly) {
  const char* domain = R"((define (domain logic)
    (:types t)
    (:constants b - t)
    (:predicates (p ?x - t) (goal-reached))
    (:action some :parameters () :precondition (exists (?x - t) (p ?x)) :effect (goal-reached))
    (:action all :parameters () :precondition (forall (?x - t) (p ?x)) :effect (goal-reached))
    (:action imp :parameters (?x - t) :precondition (imply (p ?x) (p b)) :effect (goal-reached))
    (:action either :parameters (?x - t) :precondition (or (p ?x) (= ?x b)) :effect (goal-reached))
    (:action mark :parameters (?x - t) :effect (p ?x))))";
  GroundTask t = ground_text(domain, "(define (problem l) (:domain logic) (:objects a - t) (:init (p a)) (:goal (goal-reached)))");
  auto applicable = [&](const std::string& name) {
    for (const GroundAction& a : t.actions) {
      if (t.action_name(a) == name) return t.applicable(a, t.initial);
    }
    ADD_FAILURE() << "no ground action " << name;
    return false;
  };
  EXPECT_TRUE(applicable("some()"));
  EXPECT_FALSE(applicable("all()"));
  EXPECT_FALSE(applicable("imp(a)"));  // p(a) holds, p(b) does not
  EXPECT_TRUE(applicable("imp(b)"));   // p(b) false: the implication holds
  EXPECT_TRUE(applicable("either(a)"));
  EXPECT_TRUE(applicable("either(b)"));
}

TEST(Grounding, ProblemOfAnotherDomainIsRejected) {
  Domain d = parse_domain(kToggle);
  Problem p = parse_problem("(define (problem t) (:domain toggle) (:goal (q)))", d);
  p.domain_name = "other";
  EXPECT_THROW(ground(d, p), stap::InvalidArgumentError);
}

}  // namespace
}  // namespace stap::symbolic
