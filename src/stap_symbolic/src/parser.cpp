#include "stap_symbolic/parser.hpp"

#include <fstream>
#include <set>
#include <sstream>
#include <utility>

#include "stap_symbolic/sexpr.hpp"

namespace stap::symbolic {

bool Domain::is_subtype(int sub, int super) const {
  for (int t = sub; t >= 0; t = types[t].parent) {
    if (t == super) return true;
  }
  return false;
}

namespace {

[[noreturn]] void fail(const SExpr& at, const std::string& message) { throw PddlError(at.where, message); }

[[noreturn]] void expected(const SExpr& at, const std::string& what) {
  fail(at, "expected " + what + ", found " + at.describe());
}

const SExpr& list(const SExpr& node, const std::string& what) {
  if (!node.is_list) expected(node, what);
  return node;
}

const std::string& name_token(const SExpr& node, const std::string& what) {
  if (node.is_list || node.token.empty() || node.token[0] == '?' || node.token[0] == ':') expected(node, what);
  return node.token;
}

bool has_head(const SExpr& node, std::string_view head) {
  return node.is_list && !node.items.empty() && node.items[0].is_token(head);
}

/// `a b - t c` → (name node, type node or nullptr) pairs; names without a type get `object`.
struct TypedEntry {
  const SExpr* name;
  const SExpr* type;  // nullptr: object
};

std::vector<TypedEntry> typed_list(const SExpr& node, std::size_t first) {
  std::vector<TypedEntry> entries;
  std::size_t pending = 0;
  for (std::size_t i = first; i < node.items.size(); ++i) {
    const SExpr& item = node.items[i];
    if (item.is_token("-")) {
      if (pending == 0) expected(item, "a name before '-'");
      if (i + 1 >= node.items.size()) fail(item, "expected a type after '-', found the end of the list");
      const SExpr& type = node.items[i + 1];
      if (has_head(type, "either")) fail(type, "'(either ...)' types are not supported");
      name_token(type, "a type name after '-'");
      for (std::size_t k = entries.size() - pending; k < entries.size(); ++k) entries[k].type = &type;
      pending = 0;
      ++i;
      continue;
    }
    if (item.is_list) expected(item, "a name");
    entries.push_back({&item, nullptr});
    ++pending;
  }
  return entries;
}

/// Names visible while parsing a formula: the variable scope (innermost last) and the objects.
struct Scope {
  const Domain& domain;
  const std::map<std::string, int>& objects;
  std::vector<std::pair<std::string, int>> variables;
  std::vector<std::string>* slot_names;  // grows as quantifiers allocate slots

  int type(const SExpr& node) const {
    auto it = domain.type_index.find(node.token);
    if (it == domain.type_index.end()) fail(node, "unknown type '" + node.token + "'");
    return it->second;
  }

  Term term(const SExpr& node) const {
    if (node.is_list) expected(node, "a variable or an object");
    if (!node.token.empty() && node.token[0] == '?') {
      for (auto it = variables.rbegin(); it != variables.rend(); ++it) {
        if (it->first == node.token) return {true, it->second};
      }
      fail(node, "unknown variable '" + node.token + "'");
    }
    auto it = objects.find(node.token);
    if (it == objects.end()) fail(node, "unknown object '" + node.token + "'");
    return {false, it->second};
  }

  /// Binds the quantifier's variables to new slots; returns how many were pushed.
  std::size_t bind(const SExpr& vars, std::vector<int>& slots, std::vector<int>& types) {
    list(vars, "a list of variables");
    auto entries = typed_list(vars, 0);
    for (const TypedEntry& e : entries) {
      if (e.name->token.empty() || e.name->token[0] != '?') expected(*e.name, "a variable ('?name')");
      int slot = static_cast<int>(slot_names->size());
      slot_names->push_back(e.name->token);
      slots.push_back(slot);
      types.push_back(e.type ? type(*e.type) : 0);
      variables.emplace_back(e.name->token, slot);
    }
    return entries.size();
  }
  void unbind(std::size_t count) { variables.resize(variables.size() - count); }

  void atom(const SExpr& node, int& predicate, std::vector<Term>& terms) const {
    const std::string& name = name_token(node.items[0], "a predicate name");
    auto it = domain.predicate_index.find(name);
    if (it == domain.predicate_index.end()) fail(node.items[0], "unknown predicate '" + name + "'");
    predicate = it->second;
    std::size_t arity = domain.predicates[predicate].parameter_types.size();
    if (node.items.size() - 1 != arity) {
      fail(node, "predicate '" + name + "' takes " + std::to_string(arity) + " argument(s), found " +
                     std::to_string(node.items.size() - 1));
    }
    for (std::size_t i = 1; i < node.items.size(); ++i) terms.push_back(term(node.items[i]));
  }
};

Condition parse_condition(const SExpr& node, Scope& scope) {
  Condition c;
  c.where = node.where;
  list(node, "a condition '(...)'");
  if (node.items.empty()) return c;  // () is the empty precondition
  const SExpr& head = node.items[0];
  if (head.is_list) expected(head, "a predicate name or a connective");
  const std::string& op = head.token;
  auto arity = [&](std::size_t n) {
    if (node.items.size() != n + 1) {
      fail(node, "'" + op + "' takes " + std::to_string(n) + " argument(s), found " +
                     std::to_string(node.items.size() - 1));
    }
  };
  if (op == "and" || op == "or") {
    c.kind = op == "and" ? Condition::Kind::And : Condition::Kind::Or;
    for (std::size_t i = 1; i < node.items.size(); ++i) c.parts.push_back(parse_condition(node.items[i], scope));
  } else if (op == "not") {
    arity(1);
    c.kind = Condition::Kind::Not;
    c.parts.push_back(parse_condition(node.items[1], scope));
  } else if (op == "imply") {
    arity(2);
    c.kind = Condition::Kind::Imply;
    c.parts.push_back(parse_condition(node.items[1], scope));
    c.parts.push_back(parse_condition(node.items[2], scope));
  } else if (op == "exists" || op == "forall") {
    arity(2);
    c.kind = op == "exists" ? Condition::Kind::Exists : Condition::Kind::Forall;
    std::size_t bound = scope.bind(node.items[1], c.slots, c.slot_types);
    c.parts.push_back(parse_condition(node.items[2], scope));
    scope.unbind(bound);
  } else if (op == "=") {
    arity(2);
    c.kind = Condition::Kind::Equal;
    c.terms = {scope.term(node.items[1]), scope.term(node.items[2])};
  } else {
    c.kind = Condition::Kind::Atom;
    scope.atom(node, c.predicate, c.terms);
  }
  return c;
}

Effect parse_effect(const SExpr& node, Scope& scope) {
  Effect e;
  e.where = node.where;
  list(node, "an effect '(...)'");
  if (node.items.empty()) return e;  // () is the empty effect, like (and )
  const SExpr& head = node.items[0];
  if (head.is_list) expected(head, "a predicate name, 'and', 'not', 'forall' or 'when'");
  const std::string& op = head.token;
  if (op == "and") {
    for (std::size_t i = 1; i < node.items.size(); ++i) e.parts.push_back(parse_effect(node.items[i], scope));
  } else if (op == "not") {
    if (node.items.size() != 2) fail(node, "'not' takes 1 argument, found " + std::to_string(node.items.size() - 1));
    const SExpr& atom = list(node.items[1], "an atom '(predicate ...)'");
    if (atom.items.empty() || atom.items[0].is_list) expected(atom, "an atom '(predicate ...)'");
    e.kind = Effect::Kind::Delete;
    e.where = atom.where;
    scope.atom(atom, e.predicate, e.terms);
  } else if (op == "forall") {
    if (node.items.size() != 3) fail(node, "'forall' takes 2 arguments, found " + std::to_string(node.items.size() - 1));
    e.kind = Effect::Kind::Forall;
    std::size_t bound = scope.bind(node.items[1], e.slots, e.slot_types);
    e.parts.push_back(parse_effect(node.items[2], scope));
    scope.unbind(bound);
  } else if (op == "when") {
    if (node.items.size() != 3) fail(node, "'when' takes 2 arguments, found " + std::to_string(node.items.size() - 1));
    e.kind = Effect::Kind::When;
    e.condition = parse_condition(node.items[1], scope);
    e.parts.push_back(parse_effect(node.items[2], scope));
  } else if (op == "or" || op == "exists" || op == "imply" || op == "=") {
    fail(head, "'" + op + "' is not allowed in an effect");
  } else {
    e.kind = Effect::Kind::Add;
    scope.atom(node, e.predicate, e.terms);
  }
  return e;
}

const SExpr& define_header(const SExpr& top, const std::string& kind) {
  if (!has_head(top, "define")) expected(top, "'(define ...)'");
  if (top.items.size() < 2) fail(top, "expected '(" + kind + " NAME)' after 'define', found nothing");
  const SExpr& header = top.items[1];
  if (!has_head(header, kind) || header.items.size() != 2) expected(header, "'(" + kind + " NAME)'");
  name_token(header.items[1], "a " + kind + " name");
  return header;
}

const std::set<std::string> kKnownRequirements = {
    ":strips", ":typing", ":negative-preconditions", ":disjunctive-preconditions", ":equality",
    ":existential-preconditions", ":universal-preconditions", ":quantified-preconditions",
    ":conditional-effects", ":adl"};

class DomainParser {
 public:
  explicit DomainParser(Domain& d) : d_(d) {
    d_.types.push_back({"object", -1});
    d_.type_index["object"] = 0;
  }

  void section(const SExpr& s) {
    list(s, "a section '(:keyword ...)'");
    if (s.items.empty() || s.items[0].is_list) expected(s, "a section '(:keyword ...)'");
    const std::string& key = s.items[0].token;
    if (key == ":requirements") {
      for (std::size_t i = 1; i < s.items.size(); ++i) {
        const SExpr& r = s.items[i];
        if (r.is_list || !kKnownRequirements.count(r.token)) fail(r, "unsupported requirement " + r.describe());
        d_.requirements.push_back(r.token);
      }
    } else if (key == ":types") {
      types(s);
    } else if (key == ":constants") {
      constants(s);
    } else if (key == ":predicates") {
      predicates(s);
    } else if (key == ":action") {
      action(s);
    } else {
      fail(s.items[0], "unsupported domain section " + s.items[0].describe());
    }
  }

 private:
  int declare_type(const SExpr& node) {
    const std::string& name = name_token(node, "a type name");
    auto [it, added] = d_.type_index.emplace(name, static_cast<int>(d_.types.size()));
    if (added) d_.types.push_back({name, 0});
    return it->second;
  }

  void types(const SExpr& s) {
    std::set<int> explicit_parent;
    for (const TypedEntry& e : typed_list(s, 1)) {
      if (e.name->is_token("object")) fail(*e.name, "'object' is the root type and cannot be redeclared");
      int t = declare_type(*e.name);
      int parent = e.type ? declare_type(*e.type) : 0;
      if (explicit_parent.count(t) && d_.types[t].parent != parent) {
        fail(*e.name, "type '" + e.name->token + "' declared twice with different supertypes");
      }
      if (e.type || !explicit_parent.count(t)) d_.types[t].parent = parent;
      if (e.type) explicit_parent.insert(t);
      for (int u = parent, steps = 0; u >= 0; u = d_.types[u].parent, ++steps) {
        if (u == t || steps > static_cast<int>(d_.types.size())) fail(*e.name, "type '" + e.name->token + "' is its own supertype");
      }
    }
  }

  int known_type(const TypedEntry& e) const {
    if (!e.type) return 0;
    auto it = d_.type_index.find(e.type->token);
    if (it == d_.type_index.end()) fail(*e.type, "unknown type '" + e.type->token + "'");
    return it->second;
  }

  void constants(const SExpr& s) {
    for (const TypedEntry& e : typed_list(s, 1)) {
      const std::string& name = name_token(*e.name, "a constant name");
      if (!d_.constant_index.emplace(name, static_cast<int>(d_.constants.size())).second) {
        fail(*e.name, "constant '" + name + "' declared twice");
      }
      d_.constants.push_back({name, known_type(e)});
    }
  }

  void predicates(const SExpr& s) {
    for (std::size_t i = 1; i < s.items.size(); ++i) {
      const SExpr& p = s.items[i];
      if (!p.is_list || p.items.empty()) expected(p, "a predicate declaration '(name ?x - type ...)'");
      const std::string& name = name_token(p.items[0], "a predicate name");
      Predicate pred{name, {}};
      for (const TypedEntry& e : typed_list(p, 1)) {
        if (e.name->token[0] != '?') expected(*e.name, "a variable ('?name')");
        pred.parameter_types.push_back(known_type(e));
      }
      if (name == "=" || !d_.predicate_index.emplace(name, static_cast<int>(d_.predicates.size())).second) {
        fail(p.items[0], "predicate '" + name + "' declared twice");
      }
      d_.predicates.push_back(std::move(pred));
    }
  }

  void action(const SExpr& s) {
    if (s.items.size() < 2) fail(s, "expected an action name after ':action', found nothing");
    Action a;
    a.where = s.where;
    a.name = name_token(s.items[1], "an action name");
    if (d_.action_index.count(a.name)) fail(s.items[1], "action '" + a.name + "' declared twice");
    Scope scope{d_, d_.constant_index, {}, &a.slot_names};
    const SExpr* precondition = nullptr;
    const SExpr* effect = nullptr;
    for (std::size_t i = 2; i < s.items.size(); i += 2) {
      const SExpr& key = s.items[i];
      if (key.is_list || (key.token != ":parameters" && key.token != ":precondition" && key.token != ":effect")) {
        expected(key, "':parameters', ':precondition' or ':effect'");
      }
      if (i + 1 >= s.items.size()) fail(key, "expected a value after " + key.describe() + ", found nothing");
      const SExpr& value = s.items[i + 1];
      if (key.token == ":parameters") {
        list(value, "a parameter list '(?x - type ...)'");
        for (const TypedEntry& e : typed_list(value, 0)) {
          if (e.name->token[0] != '?') expected(*e.name, "a variable ('?name')");
          for (const std::string& earlier : a.parameter_names) {
            if (earlier == e.name->token) fail(*e.name, "parameter '" + earlier + "' declared twice");
          }
          a.parameter_names.push_back(e.name->token);
          a.parameter_types.push_back(known_type(e));
          a.slot_names.push_back(e.name->token);
          scope.variables.emplace_back(e.name->token, static_cast<int>(a.slot_names.size()) - 1);
        }
      } else if (key.token == ":precondition") {
        precondition = &value;
      } else {
        effect = &value;
      }
    }
    if (precondition) a.precondition = parse_condition(*precondition, scope);
    if (effect) a.effect = parse_effect(*effect, scope);
    a.slot_count = static_cast<int>(a.slot_names.size());
    d_.action_index[a.name] = static_cast<int>(d_.actions.size());
    d_.actions.push_back(std::move(a));
  }

  Domain& d_;
};

class ProblemParser {
 public:
  ProblemParser(const Domain& d, Problem& p) : d_(d), p_(p) {
    p_.objects = d.constants;
    p_.object_index = d.constant_index;
  }

  void section(const SExpr& s) {
    list(s, "a section '(:keyword ...)'");
    if (s.items.empty() || s.items[0].is_list) expected(s, "a section '(:keyword ...)'");
    const std::string& key = s.items[0].token;
    if (key == ":domain") {
      if (s.items.size() != 2) expected(s, "'(:domain NAME)'");
      p_.domain_name = name_token(s.items[1], "a domain name");
      if (p_.domain_name != d_.name) {
        fail(s.items[1], "expected domain '" + d_.name + "', found '" + p_.domain_name + "'");
      }
    } else if (key == ":requirements") {
      // The domain's requirements govern; a problem may repeat them.
    } else if (key == ":objects") {
      objects(s);
    } else if (key == ":init") {
      init(s);
    } else if (key == ":goal") {
      if (s.items.size() != 2) expected(s, "'(:goal CONDITION)'");
      Scope scope{d_, p_.object_index, {}, &p_.goal_slot_names};
      p_.goal = parse_condition(s.items[1], scope);
      has_goal_ = true;
    } else {
      fail(s.items[0], "unsupported problem section " + s.items[0].describe());
    }
  }

  void finish(const SExpr& top) const {
    if (p_.domain_name.empty()) fail(top, "expected a '(:domain NAME)' section, found none");
    if (!has_goal_) fail(top, "expected a '(:goal ...)' section, found none");
  }

 private:
  void objects(const SExpr& s) {
    for (const TypedEntry& e : typed_list(s, 1)) {
      const std::string& name = name_token(*e.name, "an object name");
      int type = 0;
      if (e.type) {
        auto it = d_.type_index.find(e.type->token);
        if (it == d_.type_index.end()) fail(*e.type, "unknown type '" + e.type->token + "'");
        type = it->second;
      }
      auto [it, added] = p_.object_index.emplace(name, static_cast<int>(p_.objects.size()));
      if (!added) {
        // Repeating a domain constant with its own type is common and harmless; anything else is not.
        bool constant = it->second < static_cast<int>(d_.constants.size());
        if (constant && p_.objects[it->second].type == type) continue;
        fail(*e.name, "object '" + name + "' declared twice");
      }
      p_.objects.push_back({name, type});
    }
  }

  void init(const SExpr& s) {
    std::set<GroundAtom> seen;
    for (std::size_t i = 1; i < s.items.size(); ++i) {
      const SExpr& a = s.items[i];
      if (!a.is_list || a.items.empty() || a.items[0].is_list) expected(a, "a ground atom '(predicate object ...)'");
      if (a.items[0].is_token("not")) continue;  // closed world: negative facts are implicit
      if (a.items[0].is_token("=")) fail(a, "'=' is built in and cannot appear in ':init'");
      GroundAtom atom;
      std::vector<Term> terms;
      Scope scope{d_, p_.object_index, {}, nullptr};
      scope.atom(a, atom.predicate, terms);
      for (const Term& t : terms) atom.objects.push_back(t.index);
      if (seen.insert(atom).second) p_.init.push_back(std::move(atom));
    }
  }

  const Domain& d_;
  Problem& p_;
  bool has_goal_ = false;
};

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw PddlError({path, 0, 0}, "cannot read the file");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

Domain parse_domain(std::string_view text, const std::string& file) {
  SExpr top = read_sexpr(text, file);
  Domain d;
  d.name = define_header(top, "domain").items[1].token;
  DomainParser parser(d);
  for (std::size_t i = 2; i < top.items.size(); ++i) parser.section(top.items[i]);
  return d;
}

Problem parse_problem(std::string_view text, const Domain& domain, const std::string& file) {
  SExpr top = read_sexpr(text, file);
  Problem p;
  p.name = define_header(top, "problem").items[1].token;
  ProblemParser parser(domain, p);
  for (std::size_t i = 2; i < top.items.size(); ++i) parser.section(top.items[i]);
  parser.finish(top);
  return p;
}

Domain load_domain(const std::string& path) { return parse_domain(read_file(path), path); }

Problem load_problem(const std::string& path, const Domain& domain) {
  return parse_problem(read_file(path), domain, path);
}

}  // namespace stap::symbolic
