#include <gtest/gtest.h>

#include "stap_symbolic/parser.hpp"
#include "test_data.hpp"

namespace stap::symbolic {
namespace {

using testing::data;

/// The message of the PddlError that parsing throws, or "" when it parses.
std::string domain_error(const std::string& text) {
  try {
    parse_domain(text, "d.pddl");
  } catch (const PddlError& e) {
    return e.what();
  }
  return "";
}

const char* kTiny = R"((define (domain tiny)
  (:requirements :strips :typing)
  (:types block)
  (:predicates (on ?x - block ?y - block) (clear ?x - block))
  (:action noop :parameters (?x - block) :precondition (clear ?x) :effect (and ))))";

std::string problem_error(const std::string& text) {
  Domain d = parse_domain(kTiny, "d.pddl");
  try {
    parse_problem(text, d, "p.pddl");
  } catch (const PddlError& e) {
    return e.what();
  }
  return "";
}

TEST(Parser, HookReachDomainHasTheReferenceStructure) {
  Domain d = load_domain(data("hook_reach/domain.pddl"));
  EXPECT_EQ(d.name, "hook_reach");
  ASSERT_EQ(d.actions.size(), 3u);
  EXPECT_EQ(d.actions[0].name, "pick");
  EXPECT_EQ(d.actions[1].name, "place");
  EXPECT_EQ(d.actions[2].name, "pull");
  // Four levels: object > physobj > movable > tool.
  int tool = d.type_index.at("tool"), movable = d.type_index.at("movable"), physobj = d.type_index.at("physobj");
  EXPECT_EQ(d.types[tool].parent, movable);
  EXPECT_EQ(d.types[movable].parent, physobj);
  EXPECT_EQ(d.types[physobj].parent, 0);
  EXPECT_TRUE(d.is_subtype(tool, physobj));
  EXPECT_FALSE(d.is_subtype(physobj, tool));
  ASSERT_EQ(d.constants.size(), 1u);
  EXPECT_EQ(d.constants[0].name, "table");
  EXPECT_EQ(d.constants[0].type, d.type_index.at("unmovable"));
}

TEST(Parser, QuantifiedVariableShadowsTheParameterOfTheSameName) {
  Domain d = load_domain(data("hook_reach/domain.pddl"));
  const Action& pick = d.actions[0];
  ASSERT_EQ(pick.parameter_names, (std::vector<std::string>{"?a", "?b"}));
  // (and (on ?a ?b) (forall (?b - movable) (not (inhand ?b))) ...)
  const Condition& on = pick.precondition.parts[0];
  const Condition& forall = pick.precondition.parts[1];
  ASSERT_EQ(forall.kind, Condition::Kind::Forall);
  EXPECT_EQ(on.terms[1].index, 1);  // the parameter ?b
  ASSERT_EQ(forall.slots.size(), 1u);
  EXPECT_NE(forall.slots[0], 1);  // its own slot
  const Condition& inhand = forall.parts[0].parts[0];
  EXPECT_TRUE(inhand.terms[0].is_variable);
  EXPECT_EQ(inhand.terms[0].index, forall.slots[0]);
  EXPECT_EQ(pick.slot_names[static_cast<std::size_t>(forall.slots[0])], "?b");
}

TEST(Parser, OrAndExistsWithoutDeclaringThem) {
  Domain d = load_domain(data("constrained_packing/domain.pddl"));
  EXPECT_EQ(d.requirements, (std::vector<std::string>{":strips", ":typing", ":equality", ":negative-preconditions"}));
  Problem p = load_problem(data("constrained_packing/p01.pddl"), d);
  EXPECT_EQ(p.goal.kind, Condition::Kind::Or);
  EXPECT_EQ(p.goal.parts.size(), 4u);
  const Condition& hand_empty = d.actions[0].precondition.parts[1];
  EXPECT_EQ(hand_empty.kind, Condition::Kind::Not);
  EXPECT_EQ(hand_empty.parts[0].kind, Condition::Kind::Exists);
  EXPECT_EQ(d.actions[2].effect.kind, Effect::Kind::And);  // pull's empty effect
  EXPECT_TRUE(d.actions[2].effect.parts.empty());
}

TEST(Parser, ObjectsAreConstantsFirstThenProblemObjectsInOrder) {
  Domain d = load_domain(data("hook_reach/domain.pddl"));
  Problem p = load_problem(data("hook_reach/p02.pddl"), d);
  std::vector<std::string> names;
  for (const Object& o : p.objects) names.push_back(o.name);
  EXPECT_EQ(names, (std::vector<std::string>{"table", "hook", "red_box", "blue_box"}));
}

TEST(Parser, NamesAreCaseInsensitiveAndCommentsIgnored) {
  Domain d = parse_domain(R"((DEFINE (DOMAIN Tiny) ; comment (with parentheses
    (:PREDICATES (P ?X)) (:ACTION A :PARAMETERS (?X) :PRECONDITION (P ?x) :EFFECT (NOT (P ?X)))))");
  EXPECT_EQ(d.name, "tiny");
  EXPECT_EQ(d.actions.at(0).name, "a");
}

TEST(Parser, EveryConnectiveAndEffectForm) {
  Domain d = parse_domain(R"((define (domain all)
    (:requirements :adl)
    (:types thing)
    (:constants k - thing)
    (:predicates (p ?x - thing) (q ?x - thing ?y - thing) (r))
    (:action act
      :parameters (?x - thing ?y - thing)
      :precondition (and (not (= ?x ?y)) (or (p ?x) (r)) (imply (p ?y) (q ?x ?y))
                         (exists (?z - thing) (q ?z k)) (forall (?x - thing) (not (q ?x ?x))))
      :effect (and (r) (not (p ?x)) (forall (?z - thing) (when (p ?z) (q ?z ?y)))))))");
  const Condition& pre = d.actions[0].precondition;
  ASSERT_EQ(pre.parts.size(), 5u);
  EXPECT_EQ(pre.parts[0].kind, Condition::Kind::Not);
  EXPECT_EQ(pre.parts[0].parts[0].kind, Condition::Kind::Equal);
  EXPECT_EQ(pre.parts[1].kind, Condition::Kind::Or);
  EXPECT_EQ(pre.parts[2].kind, Condition::Kind::Imply);
  EXPECT_EQ(pre.parts[3].kind, Condition::Kind::Exists);
  EXPECT_FALSE(pre.parts[3].parts[0].terms[1].is_variable);  // the constant k
  EXPECT_EQ(pre.parts[4].kind, Condition::Kind::Forall);
  const Effect& eff = d.actions[0].effect;
  ASSERT_EQ(eff.parts.size(), 3u);
  EXPECT_EQ(eff.parts[0].kind, Effect::Kind::Add);
  EXPECT_EQ(eff.parts[1].kind, Effect::Kind::Delete);
  EXPECT_EQ(eff.parts[2].kind, Effect::Kind::Forall);
  EXPECT_EQ(eff.parts[2].parts[0].kind, Effect::Kind::When);
}

TEST(ParserErrors, SyntaxErrorsNameFileLineAndColumn) {
  EXPECT_EQ(domain_error("(define (domain x)\n  (:predicates (p))"),
            "d.pddl:1:1: expected ')' closing this '(', found the end of the file");
  EXPECT_EQ(domain_error("(define (domain x))\n)"), "d.pddl:2:1: expected the end of the file, found more text");
  EXPECT_EQ(domain_error(""), "d.pddl:1:1: expected '(', found the end of the file");
  EXPECT_EQ(domain_error("(domain x)"), "d.pddl:1:1: expected '(define ...)', found '(domain ...)'");
  EXPECT_EQ(domain_error("(define (domain x)\n  (:action a :parameters (?x) :precondition))"),
            "d.pddl:2:31: expected a value after ':precondition', found nothing");
  EXPECT_EQ(domain_error("(define (domain x)\n  (:action a :parameters (?x) :pre (p)))"),
            "d.pddl:2:31: expected ':parameters', ':precondition' or ':effect', found ':pre'");
  EXPECT_EQ(domain_error("(define (domain x) (:requirements :fluents))"),
            "d.pddl:1:35: unsupported requirement ':fluents'");
  EXPECT_EQ(domain_error("(define (domain x) (:types a - ))"), "d.pddl:1:30: expected a type after '-', found the end of the list");
}

TEST(ParserErrors, UnknownNamesAndWrongAritiesAreErrors) {
  const std::string head = "(define (domain x) (:types t) (:constants c - t) (:predicates (p ?x - t))\n";
  EXPECT_EQ(domain_error(head + "  (:action a :parameters (?x - t) :precondition (q ?x)))"),
            "d.pddl:2:50: unknown predicate 'q'");
  EXPECT_EQ(domain_error(head + "  (:action a :parameters (?x - u)))"), "d.pddl:2:32: unknown type 'u'");
  EXPECT_EQ(domain_error(head + "  (:action a :parameters (?x - t) :precondition (p ?y)))"),
            "d.pddl:2:52: unknown variable '?y'");
  EXPECT_EQ(domain_error(head + "  (:action a :parameters (?x - t) :precondition (p d)))"),
            "d.pddl:2:52: unknown object 'd'");
  EXPECT_EQ(domain_error(head + "  (:action a :parameters (?x - t) :precondition (p ?x c)))"),
            "d.pddl:2:49: predicate 'p' takes 1 argument(s), found 2");
  EXPECT_EQ(domain_error(head + "  (:action a :parameters (?x - t) :effect (or (p ?x))))"),
            "d.pddl:2:44: 'or' is not allowed in an effect");
  EXPECT_EQ(domain_error(head + "  (:action a :parameters (?x - t) :precondition (not (p ?x) (p c))))"),
            "d.pddl:2:49: 'not' takes 1 argument(s), found 2");
  EXPECT_EQ(domain_error("(define (domain x) (:predicates (p) (p)))"), "d.pddl:1:38: predicate 'p' declared twice");
  EXPECT_EQ(domain_error("(define (domain x) (:predicates (p))\n (:action a) (:action a))"),
            "d.pddl:2:23: action 'a' declared twice");
  EXPECT_EQ(domain_error("(define (domain x) (:predicates (p))\n (:action a :parameters (?x ?x)))"),
            "d.pddl:2:29: parameter '?x' declared twice");
  // The variable of a quantifier is not visible after it.
  EXPECT_EQ(domain_error(head + "  (:action a :parameters () :precondition (and (forall (?z - t) (p ?z)) (p ?z))))"),
            "d.pddl:2:76: unknown variable '?z'");
}

TEST(ParserErrors, ProblemErrors) {
  EXPECT_EQ(problem_error("(define (problem p) (:domain other) (:goal (and)))"),
            "p.pddl:1:30: expected domain 'tiny', found 'other'");
  EXPECT_EQ(problem_error("(define (problem p) (:domain tiny)\n (:objects a - block) (:init (clear b)) (:goal (and)))"),
            "p.pddl:2:37: unknown object 'b'");
  EXPECT_EQ(problem_error("(define (problem p) (:domain tiny)\n (:objects a - box) (:goal (and)))"),
            "p.pddl:2:16: unknown type 'box'");
  EXPECT_EQ(problem_error("(define (problem p) (:domain tiny)\n (:objects a - block) (:goal (on a)))"),
            "p.pddl:2:30: predicate 'on' takes 2 argument(s), found 1");
  EXPECT_EQ(problem_error("(define (problem p) (:domain tiny)\n (:objects a a - block) (:goal (and)))"),
            "p.pddl:2:14: object 'a' declared twice");
  EXPECT_EQ(problem_error("(define (problem p) (:domain tiny) (:objects a - block))"),
            "p.pddl:1:1: expected a '(:goal ...)' section, found none");
}

TEST(ParserErrors, UnreadableFileIsAnError) {
  Domain d = parse_domain(kTiny);
  EXPECT_THROW(load_problem("/nonexistent/p.pddl", d), PddlError);
  EXPECT_THROW(load_domain("/nonexistent/d.pddl"), PddlError);
}

TEST(Parser, EveryCommittedInstanceParses) {
  for (const char* instance : {"hook_reach/p01", "hook_reach/p02", "constrained_packing/p01", "constrained_packing/p02",
                               "blocksworld/p01", "blocksworld/p02", "blocksworld/p03", "gripper/p01", "gripper/p02",
                               "gripper/p03", "logistics/p01", "logistics/p02", "miconic/p01", "miconic/p02",
                               "hanoi/p01", "hanoi/p02", "briefcase/p01", "briefcase/p02", "ferry/p01",
                               "visitall/p01", "visitall/p02"}) {
    EXPECT_NO_THROW(testing::load_instance(instance)) << instance;
  }
}

}  // namespace
}  // namespace stap::symbolic
