// The dataset pipeline's template domains: in every symbolic state of stap_data, the calls template_valid.pddl
// admits are exactly stap_data's valid calls (so the reference's counts, pick 484 states / 1620 calls, place
// 810 / 1620, pull 130 / 216, push 65 / 108, follow from the domain), and template_invalid.pddl admits
// exactly the other type-correct calls.

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

#include "stap_data/symbolic_state.hpp"
#include "stap_symbolic/parser.hpp"
#include "stap_symbolic/task.hpp"
#include "task_planner_server/pddl_files.hpp"

namespace task_planner_server {
namespace {

namespace symbolic = stap::symbolic;
namespace data = stap::data;

// The state as a PDDL problem of `domain`: the rack, the present movables, where they are.
std::string problem_text(const data::SymbolicState& state, const std::string& domain) {
  std::string objects = " rack - rack", init = state.rack_in_workspace ? " (inworkspace rack)" : " (beyondworkspace rack)";
  for (std::size_t i = 0; i < data::kMovables.size(); ++i) {
    const std::string name = data::kMovables[i];
    switch (state.movables[i]) {
      case data::Location::kAbsent: continue;
      case data::Location::kTable: init += " (on " + name + " table)"; break;
      case data::Location::kRack: init += " (on " + name + " rack)"; break;
      case data::Location::kHand: init += " (inhand " + name + ")"; break;
    }
    objects += " " + name + (static_cast<int>(i) == data::kHookIndex ? " - tool" : " - box");
  }
  return "(define (problem s) (:domain " + domain + ") (:objects" + objects + ") (:init" + init + ") (:goal (and)))";
}

// "pick(hook, table)" of every ground action applicable in the initial state.
std::set<std::string> admitted(const symbolic::Domain& domain, const data::SymbolicState& state) {
  const symbolic::GroundTask task = symbolic::ground(domain, symbolic::parse_problem(problem_text(state, domain.name), domain));
  std::set<std::string> out;
  for (const symbolic::GroundAction& a : task.actions) {
    if (task.applicable(a, task.initial)) out.insert(task.action_name(a));
  }
  return out;
}

TEST(TemplateDomains, ValidCallsOfTheDatasetPipelineAreThoseTheValidDomainAdmits) {
  const symbolic::Domain valid = symbolic::parse_domain(read_pddl("template_valid"), "template_valid.pddl");
  const symbolic::Domain invalid = symbolic::parse_domain(read_pddl("template_invalid"), "template_invalid.pddl");
  const std::vector<data::SymbolicState> states = data::enumerate_states();
  std::map<std::string, std::pair<int, int>> counts;  // skill → (states with a call, calls)
  for (const data::SymbolicState& state : states) {
    std::set<std::string> expected;
    for (const stap::sim::Skill skill : {stap::sim::Skill::kPick, stap::sim::Skill::kPlace, stap::sim::Skill::kPull,
                                         stap::sim::Skill::kPush}) {
      const auto calls = data::valid_calls(skill, state);
      for (const auto& c : calls) expected.insert(c.to_string());
      auto& count = counts[stap::sim::to_string(skill)];
      count.first += !calls.empty();
      count.second += static_cast<int>(calls.size());
    }
    const std::set<std::string> admitted_valid = admitted(valid, state);
    ASSERT_EQ(admitted_valid, expected) << state.to_string();

    // The invalid domain: every other type-correct call, and none of the valid ones.
    const std::set<std::string> admitted_invalid = admitted(invalid, state);
    for (const std::string& call : admitted_invalid) ASSERT_EQ(expected.count(call), 0u) << call << " in " << state.to_string();
    const int movables = static_cast<int>(state.objects().size()) - 2;  // without the table and the rack
    const int boxes = movables - (state.movables[data::kHookIndex] != data::Location::kAbsent);
    const int hooks = movables - boxes;
    const int type_correct = movables * (2 + movables) + movables * 2 + boxes * hooks + boxes * hooks;
    ASSERT_EQ(static_cast<int>(admitted_invalid.size() + expected.size()), type_correct) << state.to_string();
  }
  EXPECT_EQ(counts["pick"], std::make_pair(484, 1620));
  EXPECT_EQ(counts["place"], std::make_pair(810, 1620));
  EXPECT_EQ(counts["pull"], std::make_pair(130, 216));
  EXPECT_EQ(counts["push"], std::make_pair(65, 108));
}

}  // namespace
}  // namespace task_planner_server
