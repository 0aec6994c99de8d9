#include "stap_data/symbolic_state.hpp"

#include <stdexcept>

#include "stap_core/errors.hpp"

namespace stap::data {

const char* to_string(Location location) {
  switch (location) {
    case Location::kAbsent: return "absent";
    case Location::kTable: return "table";
    case Location::kRack: return "rack";
    case Location::kHand: return "hand";
  }
  return "?";
}

int SymbolicState::held() const {
  for (std::size_t i = 0; i < movables.size(); ++i) {
    if (movables[i] == Location::kHand) return static_cast<int>(i);
  }
  return -1;
}

int SymbolicState::boxes_on_rack() const {
  int count = 0;
  for (std::size_t i = 0; i < movables.size(); ++i) {
    if (static_cast<int>(i) != kHookIndex && movables[i] == Location::kRack) ++count;
  }
  return count;
}

std::vector<sim::Predicate> SymbolicState::predicates() const {
  std::vector<sim::Predicate> out{{"on", {"rack", "table"}},
                                  {"aligned", {"rack"}},
                                  {"poslimit", {"rack"}},
                                  {rack_in_workspace ? "inworkspace" : "beyondworkspace", {"rack"}}};
  for (std::size_t i = 0; i < movables.size(); ++i) {
    switch (movables[i]) {
      case Location::kAbsent: break;
      case Location::kTable: out.push_back({"on", {kMovables[i], "table"}}); break;
      case Location::kRack: out.push_back({"on", {kMovables[i], "rack"}}); break;
      case Location::kHand: out.push_back({"inhand", {kMovables[i]}}); break;
    }
  }
  return out;
}

std::string SymbolicState::to_string() const {
  std::string text;
  for (const sim::Predicate& p : predicates()) {
    if (p.name == "aligned" || p.name == "poslimit" || (p.name == "on" && p.args[0] == "rack")) continue;
    if (!text.empty()) text += ' ';
    text += p.to_string();
  }
  return text;
}

std::vector<std::string> SymbolicState::objects() const {
  std::vector<std::string> out{"table", "rack"};
  for (std::size_t i = 0; i < movables.size(); ++i) {
    if (movables[i] != Location::kAbsent) out.push_back(kMovables[i]);
  }
  return out;
}

bool SymbolicState::operator==(const SymbolicState& other) const {
  return movables == other.movables && rack_in_workspace == other.rack_in_workspace;
}

std::vector<SymbolicState> enumerate_states() {
  constexpr int kLocations = 4;
  constexpr int n = static_cast<int>(kMovables.size());
  int combinations = 1;
  for (int i = 0; i < n; ++i) combinations *= kLocations;
  std::vector<SymbolicState> out;
  for (int rack = 0; rack < 2; ++rack) {
    for (int code = 0; code < combinations; ++code) {
      SymbolicState s;
      s.rack_in_workspace = rack == 0;
      int rest = code;
      int in_hand = 0;
      // The first movable varies slowest, so states list the hook's location first.
      for (int i = n - 1; i >= 0; --i) {
        s.movables[static_cast<std::size_t>(i)] = static_cast<Location>(rest % kLocations);
        rest /= kLocations;
        if (s.movables[static_cast<std::size_t>(i)] == Location::kHand) ++in_hand;
      }
      if (in_hand <= 1) out.push_back(s);
    }
  }
  return out;
}

std::vector<sim::SkeletonAction> valid_calls(sim::Skill skill, const SymbolicState& state) {
  std::vector<sim::SkeletonAction> out;
  const int held = state.held();
  const auto location_name = [](Location l) { return l == Location::kRack ? "rack" : "table"; };
  switch (skill) {
    case sim::Skill::kPick:
      if (held >= 0) break;
      for (std::size_t i = 0; i < state.movables.size(); ++i) {
        const Location l = state.movables[i];
        if (l == Location::kTable || l == Location::kRack) out.push_back({skill, {kMovables[i], location_name(l)}});
      }
      break;
    case sim::Skill::kPlace:
      if (held < 0) break;
      out.push_back({skill, {kMovables[static_cast<std::size_t>(held)], "table"}});
      out.push_back({skill, {kMovables[static_cast<std::size_t>(held)], "rack"}});
      break;
    case sim::Skill::kPull:
    case sim::Skill::kPush:
      if (held != kHookIndex) break;
      if (skill == sim::Skill::kPush && state.rack_in_workspace) break;
      for (std::size_t i = 1; i < state.movables.size(); ++i) {
        if (state.movables[i] != Location::kTable) continue;
        if (skill == sim::Skill::kPull) {
          out.push_back({skill, {kMovables[i], "hook"}});
        } else {
          out.push_back({skill, {kMovables[i], "hook", "rack"}});
        }
      }
      break;
  }
  return out;
}

CallTable make_call_table(sim::Skill skill) {
  CallTable table;
  table.skill = skill;
  for (const SymbolicState& state : enumerate_states()) {
    const std::vector<sim::SkeletonAction> calls = valid_calls(skill, state);
    if (calls.empty()) continue;
    const auto index = static_cast<std::uint32_t>(table.states.size());
    table.states.push_back(state);
    for (const sim::SkeletonAction& a : calls) table.calls.push_back({index, a, a.args[0] == "hook"});
  }
  // Pick and place: hook calls and box calls get half the probability mass each (reference §10.1).
  std::size_t hook_calls = 0;
  for (const DatasetCall& c : table.calls) hook_calls += c.hook_call ? 1 : 0;
  const std::size_t box_calls = table.calls.size() - hook_calls;
  const bool split = (skill == sim::Skill::kPick || skill == sim::Skill::kPlace) && hook_calls > 0 && box_calls > 0;
  for (const DatasetCall& c : table.calls) {
    table.weights.push_back(split ? 0.5 / static_cast<double>(c.hook_call ? hook_calls : box_calls)
                                  : 1.0 / static_cast<double>(table.calls.size()));
  }
  return table;
}

void keep_crowded_rack_calls(CallTable& table, int at_least) {
  if (at_least <= 0) return;
  double kept = 0.0;
  for (std::size_t c = 0; c < table.calls.size(); ++c) {
    if (table.states[table.calls[c].state].boxes_on_rack() < at_least) table.weights[c] = 0.0;
    kept += table.weights[c];
  }
  if (kept <= 0.0) {
    throw InvalidArgumentError("no " + std::string(sim::to_string(table.skill)) + " call has a state with " +
                               std::to_string(at_least) + " or more boxes on the rack");
  }
  for (double& w : table.weights) w /= kept;
}

sim::TaskSpec make_task(const CallTable& table, std::uint32_t call_index) {
  if (call_index >= table.calls.size()) {
    throw InvalidArgumentError("call index " + std::to_string(call_index) + " out of range (" +
                               std::to_string(table.calls.size()) + " calls)");
  }
  const DatasetCall& call = table.calls[call_index];
  const SymbolicState& state = table.states[call.state];
  sim::TaskSpec task;
  task.name = std::string(sim::to_string(table.skill)) + "_call_" + std::to_string(call_index);
  task.description = call.action.to_string() + " in " + state.to_string();
  task.source = "stap_data call table";
  for (const std::string& name : state.objects()) {
    sim::ObjectSlot slot;
    slot.name = name;
    slot.variants = {name};
    slot.kind = *sim::catalogue_kind(name);
    task.objects.push_back(slot);
  }
  sim::TaskVariant variant;
  variant.skeleton = {call.action};
  variant.initial_state = state.predicates();
  variant.description = task.description;
  task.variants.push_back(variant);
  return task;
}

}  // namespace stap::data
