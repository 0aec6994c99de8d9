#pragma once

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "stap_symbolic/pddl.hpp"

namespace stap::symbolic {

/// A state: one bit per fluent ground atom (GroundTask::atoms), true atoms set.
using State = std::vector<std::uint64_t>;

inline bool holds(const State& s, int atom) { return (s[atom >> 6] >> (atom & 63)) & 1u; }
inline void set_atom(State& s, int atom) { s[atom >> 6] |= std::uint64_t{1} << (atom & 63); }
inline void clear_atom(State& s, int atom) { s[atom >> 6] &= ~(std::uint64_t{1} << (atom & 63)); }

/// A ground condition in negation normal form: literals that must all hold, plus (when the condition is not
/// a plain conjunction) a tree of and/or over literals.
struct GroundCondition {
  struct Node {
    enum class Kind : std::uint8_t { Literal, And, Or };
    Kind kind = Kind::And;
    bool positive = true;  ///< Literal
    int atom = -1;         ///< Literal
    int first = 0, count = 0;  ///< And/Or: children are nodes[first .. first + count)
  };
  std::vector<int> positive, negative;
  std::vector<Node> tree;  ///< empty: only the literals; else nodes[0] is the root

  bool holds_in(const State& s) const;
  bool is_conjunction() const { return tree.empty(); }
};

struct GroundEffect {
  GroundCondition condition;  ///< evaluated on the state before the action
  bool conditional = false;
  std::vector<int> add, del;
};

struct GroundAction {
  int schema = -1;
  std::vector<int> arguments;  ///< object indices
  GroundCondition precondition;
  std::vector<GroundEffect> effects;  ///< [0] unconditional (possibly empty), then `when` effects
};

/// The grounded task: every type-correct parameter tuple of every action, in action declaration order and
/// then in tuple order (objects in Problem order: constants first; the first parameter varies slowest),
/// except those whose precondition is false by static predicates or equality alone. No relevance pruning:
/// an action that cannot matter for the goal stays.
struct GroundTask {
  Domain domain;
  Problem problem;
  std::vector<GroundAtom> atoms;  ///< fluent atoms (predicates that some effect changes), by index
  std::vector<bool> static_predicate;
  std::vector<GroundAction> actions;
  State initial;
  GroundCondition goal;
  int words = 0;  ///< 64-bit words per state

  State empty_state() const { return State(static_cast<std::size_t>(words), 0); }
  bool is_goal(const State& s) const { return goal.holds_in(s); }
  bool applicable(const GroundAction& a, const State& s) const { return a.precondition.holds_in(s); }
  /// Standard PDDL semantics: every condition on `s`; all deletes first, then all adds.
  State apply(const GroundAction& a, const State& s) const;

  /// `pick(hook, table)`
  std::string action_name(const GroundAction& a) const;
  std::string action_name(int index) const { return action_name(actions[static_cast<std::size_t>(index)]); }
  /// `(on hook table)`
  std::string atom_name(const GroundAtom& atom) const;
  /// The index of a fluent atom, or -1 when the atom is not fluent (static or never mentioned).
  int find_atom(const GroundAtom& atom) const;
  /// Whether an atom holds in `s`: fluent atoms by their bit, static atoms by the initial state.
  bool atom_holds(const GroundAtom& atom, const State& s) const;
  /// The ground action for a schema and its arguments, or -1 (unknown tuple, or pruned as statically false).
  int find_action(int schema, const std::vector<int>& arguments) const;

  struct KeyHash {
    std::size_t operator()(const std::vector<int>& key) const;
  };
  std::unordered_map<std::vector<int>, int, KeyHash> atom_index, action_index;
  std::vector<std::vector<int>> static_facts;  ///< sorted keys {predicate, objects...} of static init atoms
};

/// Grounds a parsed problem. Atom arguments are not type-checked (as in common planners: an ill-typed atom
/// is simply never true). Throws stap::InvalidArgumentError when the problem names another domain.
GroundTask ground(const Domain& domain, const Problem& problem);

}  // namespace stap::symbolic
