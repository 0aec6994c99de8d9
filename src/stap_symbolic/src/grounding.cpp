#include <algorithm>
#include <functional>

#include "stap_symbolic/task.hpp"

namespace stap::symbolic {

bool GroundCondition::holds_in(const State& s) const {
  for (int a : positive) {
    if (!holds(s, a)) return false;
  }
  for (int a : negative) {
    if (holds(s, a)) return false;
  }
  if (tree.empty()) return true;
  // Recursion over the small and/or tree; nodes[0] is the root.
  std::function<bool(int)> eval = [&](int i) -> bool {
    const Node& n = tree[static_cast<std::size_t>(i)];
    switch (n.kind) {
      case Node::Kind::Literal:
        return holds(s, n.atom) == n.positive;
      case Node::Kind::And:
        for (int k = 0; k < n.count; ++k) {
          if (!eval(n.first + k)) return false;
        }
        return true;
      case Node::Kind::Or:
        for (int k = 0; k < n.count; ++k) {
          if (eval(n.first + k)) return true;
        }
        return false;
    }
    return false;
  };
  return eval(0);
}

State GroundTask::apply(const GroundAction& a, const State& s) const {
  State next = s;
  // Conditions see the pre-state; every delete happens before every add.
  thread_local std::vector<const GroundEffect*> firing;
  firing.clear();
  for (const GroundEffect& e : a.effects) {
    if (!e.conditional || e.condition.holds_in(s)) firing.push_back(&e);
  }
  for (const GroundEffect* e : firing) {
    for (int d : e->del) clear_atom(next, d);
  }
  for (const GroundEffect* e : firing) {
    for (int d : e->add) set_atom(next, d);
  }
  return next;
}

std::string GroundTask::action_name(const GroundAction& a) const {
  std::string text = domain.actions[static_cast<std::size_t>(a.schema)].name + "(";
  for (std::size_t i = 0; i < a.arguments.size(); ++i) {
    if (i) text += ", ";
    text += problem.objects[static_cast<std::size_t>(a.arguments[i])].name;
  }
  return text + ")";
}

std::string GroundTask::atom_name(const GroundAtom& atom) const {
  std::string text = "(" + domain.predicates[static_cast<std::size_t>(atom.predicate)].name;
  for (int o : atom.objects) text += " " + problem.objects[static_cast<std::size_t>(o)].name;
  return text + ")";
}

std::size_t GroundTask::KeyHash::operator()(const std::vector<int>& key) const {
  std::size_t h = 1469598103934665603ull;
  for (int v : key) h = (h ^ static_cast<std::size_t>(v + 1)) * 1099511628211ull;
  return h;
}

namespace {

std::vector<int> key_of(const GroundAtom& atom) {
  std::vector<int> key{atom.predicate};
  key.insert(key.end(), atom.objects.begin(), atom.objects.end());
  return key;
}

}  // namespace

int GroundTask::find_atom(const GroundAtom& atom) const {
  auto it = atom_index.find(key_of(atom));
  return it == atom_index.end() ? -1 : it->second;
}

bool GroundTask::atom_holds(const GroundAtom& atom, const State& s) const {
  if (static_predicate[static_cast<std::size_t>(atom.predicate)]) {
    return std::binary_search(static_facts.begin(), static_facts.end(), key_of(atom));
  }
  int index = find_atom(atom);
  return index >= 0 && holds(s, index);
}

int GroundTask::find_action(int schema, const std::vector<int>& arguments) const {
  std::vector<int> key{schema};
  key.insert(key.end(), arguments.begin(), arguments.end());
  auto it = action_index.find(key);
  return it == action_index.end() ? -1 : it->second;
}

namespace {

/// A condition after substitution and constant folding, in negation normal form.
struct Folded {
  enum class Kind { True, False, Literal, And, Or };
  Kind kind = Kind::True;
  bool positive = true;
  int atom = -1;
  std::vector<Folded> parts;
};

class Grounder {
 public:
  explicit Grounder(GroundTask& t) : t_(t) {
    const Domain& d = t_.domain;
    t_.static_predicate.assign(d.predicates.size(), true);
    for (const Action& a : d.actions) mark_fluent(a.effect);
    objects_of_type_.resize(d.types.size());
    for (std::size_t o = 0; o < t_.problem.objects.size(); ++o) {
      for (std::size_t ty = 0; ty < d.types.size(); ++ty) {
        if (d.is_subtype(t_.problem.objects[o].type, static_cast<int>(ty))) objects_of_type_[ty].push_back(static_cast<int>(o));
      }
    }
    std::vector<int> fluent_init;
    for (const GroundAtom& atom : t_.problem.init) {
      if (t_.static_predicate[static_cast<std::size_t>(atom.predicate)]) {
        t_.static_facts.push_back(key_of(atom));
      } else {
        fluent_init.push_back(intern(atom.predicate, atom.objects));
      }
    }
    std::sort(t_.static_facts.begin(), t_.static_facts.end());
    fluent_init_ = std::move(fluent_init);
  }

  void run() {
    const Domain& d = t_.domain;
    for (std::size_t s = 0; s < d.actions.size(); ++s) ground_action(static_cast<int>(s));
    std::vector<int> env(t_.problem.goal_slot_names.size(), -1);
    t_.goal = compile(fold(t_.problem.goal, env, true));
    // Atoms are interned while grounding, so the state size is known only now.
    t_.words = static_cast<int>((t_.atoms.size() + 63) / 64);
    t_.initial = t_.empty_state();
    for (int a : fluent_init_) set_atom(t_.initial, a);
  }

 private:
  void mark_fluent(const Effect& e) {
    if (e.kind == Effect::Kind::Add || e.kind == Effect::Kind::Delete) t_.static_predicate[static_cast<std::size_t>(e.predicate)] = false;
    for (const Effect& p : e.parts) mark_fluent(p);
  }

  int intern(int predicate, const std::vector<int>& objects) {
    std::vector<int> key{predicate};
    key.insert(key.end(), objects.begin(), objects.end());
    auto [it, added] = t_.atom_index.emplace(std::move(key), static_cast<int>(t_.atoms.size()));
    if (added) t_.atoms.push_back({predicate, objects});
    return it->second;
  }

  std::vector<int> bind(const std::vector<Term>& terms, const std::vector<int>& env) const {
    std::vector<int> objects;
    objects.reserve(terms.size());
    for (const Term& term : terms) objects.push_back(term.is_variable ? env[static_cast<std::size_t>(term.index)] : term.index);
    return objects;
  }

  static Folded constant(bool value) { return {value ? Folded::Kind::True : Folded::Kind::False, true, -1, {}}; }

  /// Folds a condition under `env`; `positive` false folds its negation (De Morgan, pushed to literals).
  Folded fold(const Condition& c, std::vector<int>& env, bool positive) {
    using K = Condition::Kind;
    switch (c.kind) {
      case K::True:
        return constant(positive);
      case K::Equal: {
        auto objects = bind(c.terms, env);
        return constant((objects[0] == objects[1]) == positive);
      }
      case K::Atom: {
        auto objects = bind(c.terms, env);
        if (t_.static_predicate[static_cast<std::size_t>(c.predicate)]) {
          std::vector<int> key{c.predicate};
          key.insert(key.end(), objects.begin(), objects.end());
          bool value = std::binary_search(t_.static_facts.begin(), t_.static_facts.end(), key);
          return constant(value == positive);
        }
        return {Folded::Kind::Literal, positive, intern(c.predicate, objects), {}};
      }
      case K::Not:
        return fold(c.parts[0], env, !positive);
      case K::And:
      case K::Or: {
        bool conjunction = (c.kind == K::And) == positive;
        std::vector<Folded> parts;
        for (const Condition& p : c.parts) parts.push_back(fold(p, env, positive));
        return combine(conjunction, std::move(parts));
      }
      case K::Imply: {
        // a → b ≡ ¬a ∨ b; negated: a ∧ ¬b.
        std::vector<Folded> parts;
        parts.push_back(fold(c.parts[0], env, !positive));
        parts.push_back(fold(c.parts[1], env, positive));
        return combine(!positive, std::move(parts));
      }
      case K::Exists:
      case K::Forall: {
        bool conjunction = (c.kind == K::Forall) == positive;
        std::vector<Folded> parts;
        quantify(c.slots, c.slot_types, 0, env, [&] { parts.push_back(fold(c.parts[0], env, positive)); });
        return combine(conjunction, std::move(parts));
      }
    }
    return constant(true);
  }

  template <typename F>
  void quantify(const std::vector<int>& slots, const std::vector<int>& types, std::size_t i, std::vector<int>& env, F&& body) {
    if (i == slots.size()) {
      body();
      return;
    }
    for (int o : objects_of_type_[static_cast<std::size_t>(types[i])]) {
      env[static_cast<std::size_t>(slots[i])] = o;
      quantify(slots, types, i + 1, env, body);
    }
  }

  static Folded combine(bool conjunction, std::vector<Folded> parts) {
    Folded::Kind same = conjunction ? Folded::Kind::And : Folded::Kind::Or;
    Folded::Kind absorbing = conjunction ? Folded::Kind::False : Folded::Kind::True;
    Folded::Kind neutral = conjunction ? Folded::Kind::True : Folded::Kind::False;
    Folded out{same, true, -1, {}};
    for (Folded& p : parts) {
      if (p.kind == absorbing) return constant(!conjunction);
      if (p.kind == neutral) continue;
      if (p.kind == same) {
        for (Folded& q : p.parts) out.parts.push_back(std::move(q));
      } else {
        out.parts.push_back(std::move(p));
      }
    }
    if (out.parts.empty()) return constant(conjunction);
    if (out.parts.size() == 1) return std::move(out.parts[0]);
    return out;
  }

  static void emit(const Folded& f, std::vector<GroundCondition::Node>& nodes, int at) {
    using N = GroundCondition::Node;
    N n;
    if (f.kind == Folded::Kind::Literal) {
      n.kind = N::Kind::Literal;
      n.positive = f.positive;
      n.atom = f.atom;
      nodes[static_cast<std::size_t>(at)] = n;
      return;
    }
    n.kind = f.kind == Folded::Kind::And ? N::Kind::And : N::Kind::Or;
    n.first = static_cast<int>(nodes.size());
    n.count = static_cast<int>(f.parts.size());
    nodes[static_cast<std::size_t>(at)] = n;
    nodes.resize(nodes.size() + f.parts.size());
    for (int k = 0; k < n.count; ++k) emit(f.parts[static_cast<std::size_t>(k)], nodes, n.first + k);
  }

  /// `False` folds are compiled as an unsatisfiable pair of literals only for the goal; actions with a
  /// false precondition are pruned before this.
  GroundCondition compile(const Folded& f) {
    GroundCondition g;
    auto literal = [&](const Folded& l) { (l.positive ? g.positive : g.negative).push_back(l.atom); };
    if (f.kind == Folded::Kind::True) return g;
    if (f.kind == Folded::Kind::False) {
      g.tree.push_back({GroundCondition::Node::Kind::Or, true, -1, 0, 0});  // an empty disjunction
      return g;
    }
    if (f.kind == Folded::Kind::Literal) {
      literal(f);
      return g;
    }
    if (f.kind == Folded::Kind::Or) {
      g.tree.resize(1);
      emit(f, g.tree, 0);
      return g;
    }
    Folded rest{Folded::Kind::And, true, -1, {}};
    for (const Folded& p : f.parts) {
      if (p.kind == Folded::Kind::Literal) {
        literal(p);
      } else {
        rest.parts.push_back(p);
      }
    }
    if (!rest.parts.empty()) {
      g.tree.resize(1);
      emit(rest.parts.size() == 1 ? rest.parts[0] : rest, g.tree, 0);
    }
    return g;
  }

  void collect_effects(const Effect& e, std::vector<int>& env, const Folded& condition, std::vector<GroundEffect>& out) {
    switch (e.kind) {
      case Effect::Kind::And:
        for (const Effect& p : e.parts) collect_effects(p, env, condition, out);
        return;
      case Effect::Kind::Add:
      case Effect::Kind::Delete: {
        int atom = intern(e.predicate, bind(e.terms, env));
        GroundEffect* target = &out[0];
        if (condition.kind != Folded::Kind::True) {
          out.push_back({compile(condition), true, {}, {}});
          target = &out.back();
        }
        (e.kind == Effect::Kind::Add ? target->add : target->del).push_back(atom);
        return;
      }
      case Effect::Kind::Forall:
        quantify(e.slots, e.slot_types, 0, env, [&] { collect_effects(e.parts[0], env, condition, out); });
        return;
      case Effect::Kind::When: {
        std::vector<Folded> both{condition, fold(e.condition, env, true)};
        Folded c = combine(true, std::move(both));
        if (c.kind == Folded::Kind::False) return;
        collect_effects(e.parts[0], env, c, out);
        return;
      }
    }
  }

  void ground_action(int schema) {
    const Action& a = t_.domain.actions[static_cast<std::size_t>(schema)];
    std::vector<int> env(static_cast<std::size_t>(a.slot_count), -1);
    std::vector<int> slots(a.parameter_types.size());
    for (std::size_t i = 0; i < slots.size(); ++i) slots[i] = static_cast<int>(i);
    quantify(slots, a.parameter_types, 0, env, [&] {
      Folded pre = fold(a.precondition, env, true);
      if (pre.kind == Folded::Kind::False) return;
      GroundAction g;
      g.schema = schema;
      g.arguments.assign(env.begin(), env.begin() + static_cast<std::ptrdiff_t>(slots.size()));
      g.precondition = compile(pre);
      g.effects.push_back({});
      collect_effects(a.effect, env, constant(true), g.effects);
      merge_conditional(g.effects);
      std::vector<int> key{schema};
      key.insert(key.end(), g.arguments.begin(), g.arguments.end());
      t_.action_index.emplace(std::move(key), static_cast<int>(t_.actions.size()));
      t_.actions.push_back(std::move(g));
    });
  }

  /// Effects of one `when` arrive literal by literal; literals under the same condition (adjacent, from one
  /// `when`) become one conditional effect.
  static void merge_conditional(std::vector<GroundEffect>& effects) {
    std::vector<GroundEffect> merged;
    merged.push_back(std::move(effects[0]));
    for (std::size_t i = 1; i < effects.size(); ++i) {
      GroundEffect& e = effects[i];
      GroundEffect& last = merged.back();
      bool same = merged.size() > 1 && last.condition.positive == e.condition.positive &&
                  last.condition.negative == e.condition.negative && last.condition.tree.empty() && e.condition.tree.empty();
      if (same) {
        last.add.insert(last.add.end(), e.add.begin(), e.add.end());
        last.del.insert(last.del.end(), e.del.begin(), e.del.end());
      } else {
        merged.push_back(std::move(e));
      }
    }
    effects = std::move(merged);
  }

  GroundTask& t_;
  std::vector<std::vector<int>> objects_of_type_;
  std::vector<int> fluent_init_;
};

}  // namespace

GroundTask ground(const Domain& domain, const Problem& problem) {
  if (problem.domain_name != domain.name) {
    throw stap::InvalidArgumentError("problem '" + problem.name + "' is for domain '" + problem.domain_name +
                                     "', not '" + domain.name + "'");
  }
  GroundTask t;
  t.domain = domain;
  t.problem = problem;
  Grounder g(t);
  g.run();
  return t;
}

}  // namespace stap::symbolic
