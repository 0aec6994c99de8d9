#include "stap_data/symbolic_state.hpp"

#include <gtest/gtest.h>

#include <set>

#include "stap_sim/scene_generator.hpp"

namespace stap::data {
namespace {

using sim::Skill;

TEST(SymbolicState, EnumerationHasEveryStateOnce) {
  const std::vector<SymbolicState> states = enumerate_states();
  // 4^5 location codes, minus those with two or more movables in hand (4^5 − 3^5 − 5·3^4), times two rack zones.
  EXPECT_EQ(states.size(), 2u * (243 + 5 * 81));
  std::set<std::string> texts;
  for (const SymbolicState& s : states) texts.insert(s.to_string());
  EXPECT_EQ(texts.size(), states.size());
}

struct Counts {
  Skill skill;
  std::size_t states;
  std::size_t calls;
};

class ReferenceCounts : public ::testing::TestWithParam<Counts> {};

// stap_reference.md §10.1: pick 484 / 1620, place 810 / 1620, pull 130 / 216, push ≈ 65 / 108.
TEST_P(ReferenceCounts, StatesAndCallsMatchTheReference) {
  const CallTable table = make_call_table(GetParam().skill);
  EXPECT_EQ(table.states.size(), GetParam().states);
  EXPECT_EQ(table.calls.size(), GetParam().calls);
  double total = 0.0;
  for (double w : table.weights) total += w;
  EXPECT_NEAR(total, 1.0, 1e-12);
}

INSTANTIATE_TEST_SUITE_P(AllPrimitives, ReferenceCounts,
                         ::testing::Values(Counts{Skill::kPick, 484, 1620}, Counts{Skill::kPlace, 810, 1620},
                                           Counts{Skill::kPull, 130, 216}, Counts{Skill::kPush, 65, 108}));

TEST(CallTable, ValidCallsFollowTheTemplateDomain) {
  SymbolicState s;
  s.movables = {Location::kHand, Location::kTable, Location::kRack, Location::kAbsent, Location::kTable};
  s.rack_in_workspace = false;
  EXPECT_TRUE(valid_calls(Skill::kPick, s).empty());  // the hand is full
  ASSERT_EQ(valid_calls(Skill::kPlace, s).size(), 2u);
  EXPECT_EQ(valid_calls(Skill::kPlace, s)[1].to_string(), "place(hook, rack)");
  // Pull: only the boxes on the table; the one on the rack is not a target.
  const auto pulls = valid_calls(Skill::kPull, s);
  ASSERT_EQ(pulls.size(), 2u);
  EXPECT_EQ(pulls[0].to_string(), "pull(blue_box, hook)");
  EXPECT_EQ(pulls[1].to_string(), "pull(cyan_box, hook)");
  EXPECT_EQ(valid_calls(Skill::kPush, s).size(), 2u);
  s.rack_in_workspace = true;
  EXPECT_TRUE(valid_calls(Skill::kPush, s).empty());  // push needs the rack beyond the workspace
  s.movables[0] = Location::kTable;
  const auto picks = valid_calls(Skill::kPick, s);
  ASSERT_EQ(picks.size(), 4u);
  EXPECT_EQ(picks[2].to_string(), "pick(red_box, rack)");
}

TEST(CallTable, PickAndPlaceWeighHookAndBoxCallsHalfEach) {
  for (Skill skill : {Skill::kPick, Skill::kPlace}) {
    const CallTable table = make_call_table(skill);
    double hook = 0.0;
    for (std::size_t i = 0; i < table.calls.size(); ++i) hook += table.calls[i].hook_call ? table.weights[i] : 0.0;
    EXPECT_NEAR(hook, 0.5, 1e-12) << sim::to_string(skill);
  }
}

TEST(CallTable, CrowdedRackCallsAreTheOnlyOnesDrawn) {
  CallTable table = make_call_table(Skill::kPlace);
  const std::size_t calls = table.calls.size();
  keep_crowded_rack_calls(table, 3);
  ASSERT_EQ(table.calls.size(), calls);  // indices keep naming the same calls
  double total = 0.0;
  std::size_t kept = 0;
  for (std::size_t i = 0; i < calls; ++i) {
    const int on_rack = table.states[table.calls[i].state].boxes_on_rack();
    if (on_rack < 3) {
      EXPECT_EQ(table.weights[i], 0.0) << table.calls[i].action.to_string();
    } else {
      EXPECT_GT(table.weights[i], 0.0);
    }
    kept += table.weights[i] > 0.0 ? 1 : 0;
    total += table.weights[i];
  }
  EXPECT_NEAR(total, 1.0, 1e-12);
  EXPECT_GT(kept, 0u);
  EXPECT_LT(kept, calls);
  // With a box in the hand at most three of the four boxes can be on the rack.
  keep_crowded_rack_calls(table, 4);
  for (std::size_t i = 0; i < calls; ++i) {
    if (table.weights[i] > 0.0) {
      EXPECT_EQ(table.calls[i].action.args[0], "hook");
    }
  }
  CallTable pull = make_call_table(Skill::kPull);
  EXPECT_THROW(keep_crowded_rack_calls(pull, 4), InvalidArgumentError);  // pull needs a box on the table
}

TEST(CallTable, TaskOfACallGeneratesAScene) {
  // A state with objects on the rack, in the hand and on the table, the rack beyond the workspace.
  const CallTable table = make_call_table(Skill::kPush);
  const std::uint32_t call = static_cast<std::uint32_t>(table.calls.size() - 1);
  sim::SceneGenerator generator(make_task(table, call));
  const sim::GeneratedScene scene = generator.generate(3);
  EXPECT_EQ(scene.snapshot.held_object, "hook");
  EXPECT_EQ(scene.skeleton.at(0).to_string(), table.calls[call].action.to_string());
  for (const sim::Predicate& p : table.states[table.calls[call].state].predicates()) {
    EXPECT_TRUE(sim::holds(p, scene.objects, sim::predicate_context(scene))) << p.to_string();
  }
}

TEST(CallTable, BadCallIndexIsRefused) {
  const CallTable table = make_call_table(Skill::kPull);
  EXPECT_THROW(make_task(table, 216), InvalidArgumentError);
}

}  // namespace
}  // namespace stap::data
