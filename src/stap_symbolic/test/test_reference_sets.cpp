// The enumeration against SymK (loopless top-k, committed in data/expected/symk, PROVENANCE.md): the same
// set of skeletons. SymK's loopless plans may pass through a goal state and go on; the reference's
// enumerator yields a goal node and never expands it, so those plans (and only those) are not expected.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <set>

#include "stap_symbolic/enumerator.hpp"
#include "test_data.hpp"

namespace stap::symbolic {
namespace {

using testing::data;
using testing::plan_key;

struct Reference {
  std::string file, instance;
  int bound = 0;
};

/// "hook_reach_p02_L6.plans" → instance "hook_reach/p02", bound 6.
std::vector<Reference> references() {
  std::vector<Reference> out;
  for (const auto& entry : std::filesystem::directory_iterator(data("expected/symk"))) {
    std::string name = entry.path().filename().string();
    if (entry.path().extension() != ".plans") continue;
    std::size_t l = name.rfind("_L"), p = name.rfind("_p", l - 1);
    Reference r{entry.path().string(), name.substr(0, p) + "/" + name.substr(p + 1, l - p - 1),
                std::stoi(name.substr(l + 2))};
    out.push_back(r);
  }
  std::sort(out.begin(), out.end(), [](const Reference& a, const Reference& b) { return a.file < b.file; });
  return out;
}

TEST(ReferenceSets, EveryDomainHasASymkSet) {
  std::set<std::string> domains;
  for (const Reference& r : references()) domains.insert(r.instance.substr(0, r.instance.find('/')));
  EXPECT_EQ(domains.size(), 10u);
}

TEST(ReferenceSets, EnumerationEqualsTheSymkLooplessPlans) {
  std::size_t compared = 0, through_goal = 0;
  for (const Reference& ref : references()) {
    SCOPED_TRACE(ref.file);
    GroundTask t = testing::load_instance(ref.instance);
    std::set<std::string> expected;
    for (const auto& plan : testing::read_plan_set(ref.file)) {
      ASSERT_LE(plan.size(), static_cast<std::size_t>(ref.bound));
      ValidationResult v = validate(t, plan);
      ASSERT_TRUE(v.valid) << plan_key(plan) << ": " << v.message;
      // Does a proper prefix already reach the goal?
      std::vector<int> actions = resolve_plan(t, plan);
      State s = t.initial;
      bool passes_goal = false;
      for (std::size_t i = 0; i + 1 < actions.size(); ++i) {
        s = t.apply(t.actions[static_cast<std::size_t>(actions[i])], s);
        passes_goal = passes_goal || t.is_goal(s);
      }
      if (passes_goal) {
        ++through_goal;
      } else {
        expected.insert(plan_key(plan));
      }
    }
    EnumeratorOptions o;
    o.max_depth = ref.bound;
    o.timeout_s = 0;
    SkeletonEnumerator e(t, o);
    std::vector<std::string> found;
    std::vector<int> skeleton;
    while (e.next(skeleton) == EnumerationStatus::Found) found.push_back(plan_key(t, skeleton));
    std::set<std::string> found_set(found.begin(), found.end());
    EXPECT_EQ(found_set.size(), found.size()) << "a skeleton was yielded twice";
    for (const std::string& p : expected) EXPECT_TRUE(found_set.count(p)) << "missing: " << p;
    for (const std::string& p : found_set) EXPECT_TRUE(expected.count(p)) << "not in SymK's set: " << p;
    compared += expected.size();
  }
  EXPECT_GT(compared, 100u);  // 151 of the 250 SymK plans; the other 99 pass through a goal
  EXPECT_GT(through_goal, 0u) << "the data should include plans that pass through a goal";
}

}  // namespace
}  // namespace stap::symbolic
