#include "stap_symbolic/validator.hpp"

#include <cctype>
#include <optional>
#include <sstream>

namespace stap::symbolic {

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string trim(const std::string& s) {
  std::size_t b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  std::size_t e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

/// Splits on spaces and the given separators, dropping empty pieces.
std::vector<std::string> split(const std::string& s, const std::string& separators) {
  std::vector<std::string> out;
  std::string piece;
  for (char c : s) {
    if (std::isspace(static_cast<unsigned char>(c)) || separators.find(c) != std::string::npos) {
      if (!piece.empty()) out.push_back(piece);
      piece.clear();
    } else {
      piece.push_back(c);
    }
  }
  if (!piece.empty()) out.push_back(piece);
  return out;
}

}  // namespace

std::vector<PlanStep> parse_plan(std::string_view text, const std::string& file) {
  std::vector<PlanStep> plan;
  std::istringstream in{std::string(text)};
  std::string raw;
  for (int line = 1; std::getline(in, raw); ++line) {
    std::string s = trim(raw);
    if (s.empty() || s[0] == ';') continue;
    std::size_t digits = 0;
    while (digits < s.size() && std::isdigit(static_cast<unsigned char>(s[digits]))) ++digits;
    if (digits > 0 && digits < s.size() && (s[digits] == ':' || s[digits] == '.')) s = trim(s.substr(digits + 1));
    auto bad = [&](const std::string& why) {
      return PlanFormatError(file + ":" + std::to_string(line) + ": " + why + ", found '" + trim(raw) + "'");
    };
    PlanStep step;
    std::vector<std::string> words;
    if (s.front() == '(') {
      if (s.back() != ')') throw bad("expected '(action object ...)'");
      words = split(s.substr(1, s.size() - 2), "");
    } else {
      std::size_t open = s.find('(');
      if (open == std::string::npos || s.back() != ')') throw bad("expected 'action(object, ...)' or '(action object ...)'");
      words = split(s.substr(0, open), "");
      if (words.size() != 1) throw bad("expected one action name before '('");
      auto args = split(s.substr(open + 1, s.size() - open - 2), ",");
      words.insert(words.end(), args.begin(), args.end());
    }
    if (words.empty()) throw bad("expected an action name");
    for (const std::string& w : words) {
      if (w.find_first_of("(),") != std::string::npos) throw bad("unexpected '" + w + "'");
    }
    step.action = lower(words[0]);
    for (std::size_t i = 1; i < words.size(); ++i) step.arguments.push_back(lower(words[i]));
    plan.push_back(std::move(step));
  }
  return plan;
}

namespace {

std::string step_text(const PlanStep& step) {
  std::string text = step.action + "(";
  for (std::size_t i = 0; i < step.arguments.size(); ++i) text += (i ? ", " : "") + step.arguments[i];
  return text + ")";
}

/// Schema and object indices of a step; throws PlanFormatError naming the step.
std::pair<int, std::vector<int>> resolve_step(const GroundTask& task, const PlanStep& step, std::size_t number) {
  const std::string where = "step " + std::to_string(number + 1) + " " + step_text(step) + ": ";
  auto a = task.domain.action_index.find(step.action);
  if (a == task.domain.action_index.end()) throw PlanFormatError(where + "unknown action '" + step.action + "'");
  const Action& action = task.domain.actions[static_cast<std::size_t>(a->second)];
  if (step.arguments.size() != action.parameter_types.size()) {
    throw PlanFormatError(where + "'" + action.name + "' takes " + std::to_string(action.parameter_types.size()) +
                          " argument(s), found " + std::to_string(step.arguments.size()));
  }
  std::vector<int> objects;
  for (const std::string& name : step.arguments) {
    auto o = task.problem.object_index.find(name);
    if (o == task.problem.object_index.end()) throw PlanFormatError(where + "unknown object '" + name + "'");
    objects.push_back(o->second);
  }
  return {a->second, objects};
}

/// Lifted evaluation of a condition under a binding, for explanations (the ground task folds conditions
/// away, so it cannot say which conjunct failed).
class Explainer {
 public:
  Explainer(const GroundTask& t, const State& s, std::vector<int>& env, const std::vector<std::string>& names)
      : t_(t), s_(s), env_(env), names_(names) {}

  bool eval(const Condition& c) {
    using K = Condition::Kind;
    switch (c.kind) {
      case K::True: return true;
      case K::Atom: return t_.atom_holds({c.predicate, bind(c.terms)}, s_);
      case K::Equal: {
        auto o = bind(c.terms);
        return o[0] == o[1];
      }
      case K::Not: return !eval(c.parts[0]);
      case K::And:
        for (const Condition& p : c.parts) {
          if (!eval(p)) return false;
        }
        return true;
      case K::Or:
        for (const Condition& p : c.parts) {
          if (eval(p)) return true;
        }
        return false;
      case K::Imply: return !eval(c.parts[0]) || eval(c.parts[1]);
      case K::Exists:
      case K::Forall: {
        bool forall = c.kind == K::Forall;
        return !first_binding(c, [&] { return eval(c.parts[0]) != forall; }) == forall;
      }
    }
    return false;
  }

  /// The first false conjunct (descending through and and forall), printed with the binding substituted.
  std::string explain(const Condition& c) {
    if (c.kind == Condition::Kind::And) {
      for (const Condition& p : c.parts) {
        if (!eval(p)) return explain(p);
      }
    }
    if (c.kind == Condition::Kind::Forall) {
      std::string found;
      first_binding(c, [&] {
        if (eval(c.parts[0])) return false;
        found = explain(c.parts[0]);
        return true;
      });
      if (!found.empty()) return found;
    }
    return print(c);
  }

 private:
  std::vector<int> bind(const std::vector<Term>& terms) const {
    std::vector<int> o;
    for (const Term& term : terms) o.push_back(term.is_variable ? env_[static_cast<std::size_t>(term.index)] : term.index);
    return o;
  }

  /// Tries the quantifier's bindings in object order until `stop()` is true; returns whether it was.
  template <typename F>
  bool first_binding(const Condition& c, F&& stop, std::size_t i = 0) {
    if (i == c.slots.size()) return stop();
    for (std::size_t o = 0; o < t_.problem.objects.size(); ++o) {
      if (!t_.domain.is_subtype(t_.problem.objects[o].type, c.slot_types[i])) continue;
      env_[static_cast<std::size_t>(c.slots[i])] = static_cast<int>(o);
      if (first_binding(c, stop, i + 1)) return true;
    }
    return false;
  }

  std::string term(const Term& term) const {
    if (!term.is_variable) return t_.problem.objects[static_cast<std::size_t>(term.index)].name;
    int o = env_[static_cast<std::size_t>(term.index)];
    return o >= 0 ? t_.problem.objects[static_cast<std::size_t>(o)].name : names_[static_cast<std::size_t>(term.index)];
  }

  std::string print(const Condition& c) {
    using K = Condition::Kind;
    auto join = [&](const char* op) {
      std::string text = std::string("(") + op;
      for (const Condition& p : c.parts) text += " " + print(p);
      return text + ")";
    };
    switch (c.kind) {
      case K::True: return "(and)";
      case K::Atom: {
        std::string text = "(" + t_.domain.predicates[static_cast<std::size_t>(c.predicate)].name;
        for (const Term& x : c.terms) text += " " + term(x);
        return text + ")";
      }
      case K::Equal: return "(= " + term(c.terms[0]) + " " + term(c.terms[1]) + ")";
      case K::Not: return "(not " + print(c.parts[0]) + ")";
      case K::And: return join("and");
      case K::Or: return join("or");
      case K::Imply: return join("imply");
      case K::Exists:
      case K::Forall: {
        std::string text = c.kind == K::Exists ? "(exists (" : "(forall (";
        std::vector<int> saved;
        for (std::size_t i = 0; i < c.slots.size(); ++i) {
          text += (i ? " " : "") + names_[static_cast<std::size_t>(c.slots[i])] + " - " +
                  t_.domain.types[static_cast<std::size_t>(c.slot_types[i])].name;
          saved.push_back(env_[static_cast<std::size_t>(c.slots[i])]);
          env_[static_cast<std::size_t>(c.slots[i])] = -1;  // print the bound variables by name
        }
        text += ") " + print(c.parts[0]) + ")";
        for (std::size_t i = 0; i < c.slots.size(); ++i) env_[static_cast<std::size_t>(c.slots[i])] = saved[i];
        return text;
      }
    }
    return "?";
  }

  const GroundTask& t_;
  const State& s_;
  std::vector<int>& env_;
  const std::vector<std::string>& names_;
};

}  // namespace

std::vector<int> resolve_plan(const GroundTask& task, const std::vector<PlanStep>& plan) {
  std::vector<int> actions;
  for (std::size_t i = 0; i < plan.size(); ++i) {
    auto [schema, objects] = resolve_step(task, plan[i], i);
    actions.push_back(task.find_action(schema, objects));
  }
  return actions;
}

ValidationResult validate(const GroundTask& task, const std::vector<PlanStep>& plan) {
  ValidationResult r;
  State s = task.initial;
  for (std::size_t i = 0; i < plan.size(); ++i) {
    auto [schema, objects] = resolve_step(task, plan[i], i);
    const Action& action = task.domain.actions[static_cast<std::size_t>(schema)];
    const std::string where = "step " + std::to_string(i + 1) + " " + step_text(plan[i]) + ": ";
    auto fail = [&](const std::string& why) {
      r.failed_step = static_cast<int>(i);
      r.message = where + why;
      r.final_state = s;
      return r;
    };
    for (std::size_t k = 0; k < objects.size(); ++k) {
      const Object& o = task.problem.objects[static_cast<std::size_t>(objects[k])];
      int type = action.parameter_types[k];
      if (!task.domain.is_subtype(o.type, type)) {
        return fail("argument " + std::to_string(k + 1) + " '" + o.name + "' is not of type '" +
                    task.domain.types[static_cast<std::size_t>(type)].name + "'");
      }
    }
    std::vector<int> env(static_cast<std::size_t>(action.slot_count), -1);
    std::copy(objects.begin(), objects.end(), env.begin());
    Explainer explainer(task, s, env, action.slot_names);
    if (!explainer.eval(action.precondition)) return fail("precondition " + explainer.explain(action.precondition) + " is false");
    int ground = task.find_action(schema, objects);
    if (ground < 0) return fail("precondition is false by static facts");  // unreachable: eval agreed above
    s = task.apply(task.actions[static_cast<std::size_t>(ground)], s);
  }
  r.final_state = s;
  std::vector<int> env(task.problem.goal_slot_names.size(), -1);
  Explainer explainer(task, s, env, task.problem.goal_slot_names);
  if (!explainer.eval(task.problem.goal)) {
    r.message = "after " + std::to_string(plan.size()) + " step(s) the goal is not reached: " +
                explainer.explain(task.problem.goal) + " is false";
    return r;
  }
  r.valid = true;
  r.message = "valid: " + std::to_string(plan.size()) + " step(s) reach the goal";
  return r;
}

std::vector<PlanStep> to_steps(const GroundTask& task, const std::vector<int>& plan) {
  std::vector<PlanStep> steps;
  for (int a : plan) {
    const GroundAction& g = task.actions.at(static_cast<std::size_t>(a));
    PlanStep step{task.domain.actions[static_cast<std::size_t>(g.schema)].name, {}};
    for (int o : g.arguments) step.arguments.push_back(task.problem.objects[static_cast<std::size_t>(o)].name);
    steps.push_back(std::move(step));
  }
  return steps;
}

ValidationResult validate(const GroundTask& task, const std::vector<int>& plan) {
  return validate(task, to_steps(task, plan));
}

std::string format_plan(const GroundTask& task, const std::vector<int>& plan) {
  std::string text;
  for (int a : plan) text += task.action_name(a) + "\n";
  return text;
}

}  // namespace stap::symbolic
