#pragma once

#include <map>
#include <string>
#include <vector>

#include "stap_symbolic/errors.hpp"

namespace stap::symbolic {

/// A type; `parent` is -1 only for the root `object` (index 0).
struct Type {
  std::string name;
  int parent = -1;
};

/// An object of the domain (a constant) or the problem. Objects are numbered constants first, then the
/// problem's objects, in declaration order: grounding enumerates them in this order.
struct Object {
  std::string name;
  int type = 0;
};

struct Predicate {
  std::string name;
  std::vector<int> parameter_types;
};

/// An argument of an atom: a variable slot of the enclosing action/quantifiers, or an object.
struct Term {
  bool is_variable = false;
  int index = 0;  ///< variable slot or object index
};

/// A condition (precondition, `when` condition, goal). Variables are resolved to slots at parse time, so
/// a quantifier that reuses an outer name gets a slot of its own (lexical shadowing).
struct Condition {
  enum class Kind { True, Atom, Equal, Not, And, Or, Imply, Exists, Forall };
  Kind kind = Kind::True;
  int predicate = -1;            ///< Atom
  std::vector<Term> terms;       ///< Atom (arguments), Equal (two)
  std::vector<Condition> parts;  ///< Not (1), And/Or (n), Imply (2), Exists/Forall (1: the body)
  std::vector<int> slots;        ///< Exists/Forall: the bound variables' slots
  std::vector<int> slot_types;   ///< Exists/Forall: their types
  SourceLocation where;
};

/// An effect: a conjunction of literals, `forall` and `when` (nested as PDDL allows).
struct Effect {
  enum class Kind { And, Add, Delete, Forall, When };
  Kind kind = Kind::And;
  int predicate = -1;  ///< Add/Delete
  std::vector<Term> terms;
  std::vector<Effect> parts;  ///< And (n), Forall (1), When (1: the effect)
  Condition condition;        ///< When
  std::vector<int> slots;     ///< Forall
  std::vector<int> slot_types;
  SourceLocation where;
};

struct Action {
  std::string name;
  std::vector<std::string> parameter_names;
  std::vector<int> parameter_types;  ///< parameters occupy slots 0..n-1
  Condition precondition;
  Effect effect;
  int slot_count = 0;  ///< parameters + every quantified variable
  std::vector<std::string> slot_names;
  SourceLocation where;
};

struct Domain {
  std::string name;
  std::vector<std::string> requirements;
  std::vector<Type> types;  ///< [0] is `object`
  std::vector<Object> constants;
  std::vector<Predicate> predicates;
  std::vector<Action> actions;
  std::map<std::string, int> type_index, constant_index, predicate_index, action_index;

  /// True when type `sub` is `super` or one of its descendants.
  bool is_subtype(int sub, int super) const;
};

struct GroundAtom {
  int predicate = -1;
  std::vector<int> objects;
  bool operator<(const GroundAtom& other) const {
    return predicate != other.predicate ? predicate < other.predicate : objects < other.objects;
  }
  bool operator==(const GroundAtom& other) const {
    return predicate == other.predicate && objects == other.objects;
  }
};

struct Problem {
  std::string name;
  std::string domain_name;
  std::vector<Object> objects;  ///< the domain's constants first, then the problem's objects
  std::map<std::string, int> object_index;
  std::vector<GroundAtom> init;
  Condition goal;
  std::vector<std::string> goal_slot_names;  ///< the goal's quantified variables, by slot
};

}  // namespace stap::symbolic
