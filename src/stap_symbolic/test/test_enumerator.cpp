#include <gtest/gtest.h>

#include <algorithm>

#include "stap_symbolic/enumerator.hpp"
#include "test_data.hpp"

namespace stap::symbolic {
namespace {

using testing::ground_text;
using testing::load_instance;
using testing::plan_key;

std::vector<std::vector<int>> all_skeletons(const GroundTask& t, EnumeratorOptions options = {}) {
  SkeletonEnumerator e(t, std::move(options));
  std::vector<std::vector<int>> out;
  std::vector<int> s;
  while (e.next(s) == EnumerationStatus::Found) out.push_back(s);
  return out;
}

std::vector<std::string> keys(const GroundTask& t, const std::vector<std::vector<int>>& plans) {
  std::vector<std::string> k;
  for (const auto& p : plans) k.push_back(plan_key(t, p));
  return k;
}

TEST(Enumerator, HookReachYieldsTheDirectPickFirstAndTheHookSkeleton) {
  GroundTask t = load_instance("hook_reach/p01");
  auto k = keys(t, all_skeletons(t));
  ASSERT_FALSE(k.empty());
  EXPECT_EQ(k.front(), "pick(red_box, table)");
  EXPECT_NE(std::find(k.begin(), k.end(), "pick(hook, table); pull(red_box, hook); place(hook, table); pick(red_box, table)"),
            k.end());
}

TEST(Enumerator, OrderIsLengthThenActionOrderAndEverySkeletonIsValidAndLoopless) {
  for (const char* instance : {"hook_reach/p01", "hook_reach/p02", "constrained_packing/p01", "constrained_packing/p02",
                               "logistics/p01", "hanoi/p02", "briefcase/p01"}) {
    GroundTask t = load_instance(instance);
    auto plans = all_skeletons(t);
    ASSERT_FALSE(plans.empty()) << instance;
    for (std::size_t i = 1; i < plans.size(); ++i) {
      const auto& a = plans[i - 1];
      const auto& b = plans[i];
      EXPECT_TRUE(a.size() < b.size() || (a.size() == b.size() && a < b)) << instance << " skeleton " << i;
    }
    for (const auto& p : plans) {
      EXPECT_LE(p.size(), 4u);
      EXPECT_TRUE(validate(t, p).valid) << plan_key(t, p);
      std::vector<State> path{t.initial};
      for (int a : p) path.push_back(t.apply(t.actions[static_cast<std::size_t>(a)], path.back()));
      for (std::size_t i = 0; i < path.size(); ++i) {
        for (std::size_t j = i + 1; j < path.size(); ++j) EXPECT_NE(path[i], path[j]) << "loop in " << plan_key(t, p);
        if (i + 1 < path.size()) {
          EXPECT_FALSE(t.is_goal(path[i])) << "passes a goal: " << plan_key(t, p);
        }
      }
    }
  }
}

// A line of rooms a - b - c - d; the goal is to be in b or d.
const char* kLine = R"((define (domain line)
  (:predicates (in ?x) (door ?x ?y))
  (:action go :parameters (?x ?y) :precondition (and (in ?x) (door ?x ?y)) :effect (and (not (in ?x)) (in ?y)))))";

TEST(Enumerator, GoalNodeIsYieldedAndNotExpanded) {
  GroundTask t = ground_text(kLine, R"((define (problem p) (:domain line) (:objects a b c d)
    (:init (in a) (door a b) (door b c) (door c d) (door a c))
    (:goal (or (in b) (in d)))))");
  // a-b is a goal; a-b-c-d would pass through it. a-c-d does not.
  EXPECT_EQ(keys(t, all_skeletons(t)), (std::vector<std::string>{"go(a, b)", "go(a, c); go(c, d)"}));
}

TEST(Enumerator, InitialGoalYieldsTheEmptySkeletonOnly) {
  GroundTask t = ground_text(kLine, R"((define (problem p) (:domain line) (:objects a b)
    (:init (in a) (door a b) (door b a)) (:goal (in a))))");
  auto plans = all_skeletons(t);
  ASSERT_EQ(plans.size(), 1u);
  EXPECT_TRUE(plans[0].empty());
}

TEST(Enumerator, LoopCheckIsOnTheOwnPathOnlyNoClosedList) {
  // Two doors into the same room from two rooms reached in either order: the same final state twice.
  const char* domain = R"((define (domain flags)
    (:predicates (set ?x) (flag ?x))
    (:action raise :parameters (?x) :precondition (and (flag ?x) (not (set ?x))) :effect (set ?x))
    (:action lower :parameters (?x) :precondition (set ?x) :effect (not (set ?x)))))";
  GroundTask t = ground_text(domain, R"((define (problem p) (:domain flags) (:objects f g)
    (:init (flag f) (flag g)) (:goal (and (set f) (set g)))))");
  // Both orders end in the same state (a closed list would drop the second); raise(f), lower(f), ... returns
  // to the initial state on its own path and is dropped.
  EXPECT_EQ(keys(t, all_skeletons(t)), (std::vector<std::string>{"raise(f); raise(g)", "raise(g); raise(f)"}));
}

TEST(Enumerator, MaxDepthBoundsTheLength) {
  GroundTask t = load_instance("hook_reach/p01");
  EnumeratorOptions o;
  o.max_depth = 1;
  EXPECT_EQ(keys(t, all_skeletons(t, o)), (std::vector<std::string>{"pick(red_box, table)"}));
  o.max_depth = 0;
  EXPECT_TRUE(all_skeletons(t, o).empty());
  o.max_depth = -1;
  EXPECT_THROW(SkeletonEnumerator(t, o), stap::InvalidArgumentError);
}

/// A clock that advances by one second every time it is read.
struct TickingClock {
  std::shared_ptr<double> t = std::make_shared<double>(0.0);
  std::function<double()> fn() {
    auto shared = t;
    return [shared] { return (*shared) += 1.0; };
  }
};

TEST(Enumerator, TimeoutIsPerCallAndTheNextCallResumes) {
  GroundTask t = load_instance("blocksworld/p03");
  EnumeratorOptions o;
  o.max_depth = 8;
  auto expected = all_skeletons(t, o);
  ASSERT_GT(expected.size(), 1u);
  TickingClock clock;
  o.timeout_s = 3.5;  // a few node pops per call
  o.clock = clock.fn();
  SkeletonEnumerator e(t, o);
  std::vector<std::vector<int>> found;
  std::vector<int> s;
  int timeouts = 0;
  for (;;) {
    EnumerationStatus status = e.next(s);
    if (status == EnumerationStatus::Found) {
      found.push_back(s);
    } else if (status == EnumerationStatus::Timeout) {
      ++timeouts;
    } else {
      EXPECT_EQ(status, EnumerationStatus::Exhausted);
      break;
    }
  }
  EXPECT_GT(timeouts, 0);
  EXPECT_EQ(found, expected) << "timeouts must lose no skeleton";
}

TEST(Enumerator, DeadlineIsTotalAndFinal) {
  GroundTask t = load_instance("blocksworld/p01");
  TickingClock clock;
  EnumeratorOptions o;
  o.max_depth = 8;
  o.timeout_s = 0;  // none
  o.deadline_s = 20;
  o.clock = clock.fn();
  SkeletonEnumerator e(t, o);
  std::vector<int> s;
  EnumerationStatus status;
  while ((status = e.next(s)) == EnumerationStatus::Found) {
  }
  EXPECT_EQ(status, EnumerationStatus::Deadline);
  EXPECT_EQ(e.next(s), EnumerationStatus::Deadline);
  EXPECT_GE(*clock.t, 20.0);
}

TEST(Enumerator, RealClockTimeoutStopsALargeEnumeration) {
  // The 3 x 3 grid with an extra cell no door leads to: no skeleton exists, the tree is huge.
  std::string problem = testing::read_text(testing::data("visitall/p02.pddl"));
  problem.replace(problem.find("c22 - place"), 11, "c22 unreachable - place");
  problem.replace(problem.rfind("(visited c22)"), 13, "(visited c22) (visited unreachable)");
  Domain d = load_domain(testing::data("visitall/domain.pddl"));
  GroundTask t = ground(d, parse_problem(problem, d));
  EnumeratorOptions o;
  o.max_depth = 30;
  o.timeout_s = 0.05;
  SkeletonEnumerator e(t, o);
  std::vector<int> s;
  auto start = std::chrono::steady_clock::now();
  EnumerationStatus status = EnumerationStatus::Found;
  while (status == EnumerationStatus::Found) status = e.next(s);
  double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(status, EnumerationStatus::Timeout);
  EXPECT_LT(elapsed, 5.0);
}

}  // namespace
}  // namespace stap::symbolic
