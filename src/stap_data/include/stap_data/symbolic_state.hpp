#pragma once

/// @file
/// The symbolic states of the dataset pipeline and the primitive calls valid in each (stap_reference.md
/// §10.1): the table and the rack are always there; each movable (the hook and the four boxes) is absent, on
/// the table, on the rack or in the hand, with at most one in the hand; the rack stands in the workspace or
/// beyond it. The valid calls are those of the reference's template domain:
///   - pick(a, b): the hand is empty and a is on b;
///   - place(a, b): a is in the hand and b is the table or the rack;
///   - pull(box, hook): the hook is in the hand and the box is on the table;
///   - push(box, hook, rack): as pull, and the rack is beyond the workspace.
/// Counts (tested): pick 484 states / 1620 calls, place 810 / 1620, pull 130 / 216, push 65 / 108.
///
/// States and calls are enumerated in a fixed order (movables hook, blue, red, yellow, cyan; locations
/// absent, table, rack, hand; rack in the workspace before beyond), so an index names the same call in every
/// build and every shard.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "stap_sim/predicates.hpp"
#include "stap_sim/primitive.hpp"
#include "stap_sim/task_spec.hpp"

namespace stap::data {

/// The movable objects, in enumeration order.
inline constexpr std::array<const char*, 5> kMovables{"hook", "blue_box", "red_box", "yellow_box", "cyan_box"};
inline constexpr int kHookIndex = 0;

enum class Location : std::uint8_t { kAbsent, kTable, kRack, kHand };
const char* to_string(Location location);

struct SymbolicState {
  std::array<Location, kMovables.size()> movables{};
  bool rack_in_workspace = true;

  /// The held movable's index, or −1 with the hand empty.
  int held() const;
  /// How many boxes (not the hook) are on the rack.
  int boxes_on_rack() const;
  /// "inhand(hook) on(blue_box, table) on(red_box, rack) beyondworkspace(rack)" (absent objects omitted).
  std::string to_string() const;
  /// The predicates a scene of this state must satisfy: the rack on the table, aligned, at its position
  /// limit and in or beyond the workspace; every present movable on its support or in the hand.
  std::vector<sim::Predicate> predicates() const;
  /// Table, rack, then the present movables in enumeration order.
  std::vector<std::string> objects() const;
  bool operator==(const SymbolicState& other) const;
};

/// A one-step task: a call valid in a symbolic state.
struct DatasetCall {
  std::uint32_t state = 0;  ///< index into the state list it was enumerated with
  sim::SkeletonAction action;
  /// Whether the call acts on the hook (pick/place of the hook), for the reference's 50/50 weighting.
  bool hook_call = false;
};

/// Every symbolic state (4 locations per movable, ≤ 1 in hand, rack in or beyond the workspace).
std::vector<SymbolicState> enumerate_states();

/// The calls of `skill` valid in `state` (the file comment's rules), in argument order.
std::vector<sim::SkeletonAction> valid_calls(sim::Skill skill, const SymbolicState& state);

/// The states in which `skill` has a valid call, and those calls, for a dataset of `skill`.
struct CallTable {
  sim::Skill skill = sim::Skill::kPick;
  std::vector<SymbolicState> states;
  std::vector<DatasetCall> calls;
  /// Sampling weight of each call: pick and place give hook calls and box calls half the mass each (when
  /// both exist), pull and push weigh all calls alike. Sums to 1.
  std::vector<double> weights;
};
CallTable make_call_table(sim::Skill skill);

/// Leaves only the calls of states with at least `at_least` boxes on the rack in the draw: the other calls
/// keep their indices but weigh 0, and the kept weights are scaled to sum to 1 (a supplement of crowded-rack
/// data; 0 keeps the table as it is).
/// @throws stap::InvalidArgumentError when no call is left.
void keep_crowded_rack_calls(CallTable& table, int at_least);

/// The one-step task of `call`: the state's objects as fixed slots, its predicates as the initial state and
/// the call as the skeleton, for sim::SceneGenerator.
sim::TaskSpec make_task(const CallTable& table, std::uint32_t call_index);

}  // namespace stap::data
