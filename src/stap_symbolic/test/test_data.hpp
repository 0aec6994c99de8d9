#pragma once
// Shared helpers of the stap_symbolic tests: the committed PDDL instances and their expected results.

#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "stap_symbolic/parser.hpp"
#include "stap_symbolic/task.hpp"
#include "stap_symbolic/validator.hpp"

namespace stap::symbolic::testing {

inline std::string data(const std::string& relative) { return std::string(STAP_SYMBOLIC_DATA) + "/" + relative; }

/// "hook_reach/p01" → the grounded task of hook_reach/domain.pddl and hook_reach/p01.pddl.
inline GroundTask load_instance(const std::string& instance) {
  std::string domain_dir = instance.substr(0, instance.find('/'));
  Domain d = load_domain(data(domain_dir + "/domain.pddl"));
  Problem p = load_problem(data(instance + ".pddl"), d);
  return ground(d, p);
}

inline GroundTask ground_text(const std::string& domain, const std::string& problem) {
  Domain d = parse_domain(domain, "domain.pddl");
  return ground(d, parse_problem(problem, d, "problem.pddl"));
}

inline std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A plan as text, `name(a, b)` actions joined by "; ", for readable set comparisons.
inline std::string plan_key(const GroundTask& task, const std::vector<int>& plan) {
  std::string key;
  for (int a : plan) key += (key.empty() ? "" : "; ") + task.action_name(a);
  return key;
}

inline std::string plan_key(const std::vector<PlanStep>& plan) {
  std::string key;
  for (const PlanStep& s : plan) {
    std::string step = s.action + "(";
    for (std::size_t i = 0; i < s.arguments.size(); ++i) step += (i ? ", " : "") + s.arguments[i];
    key += (key.empty() ? "" : "; ") + step + ")";
  }
  return key;
}

/// SymK's plans as committed: one plan a line, its actions as `(name a b)` groups.
inline std::vector<std::vector<PlanStep>> read_plan_set(const std::string& path) {
  std::vector<std::vector<PlanStep>> plans;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::string lines;
    for (char c : line) {
      lines.push_back(c);
      if (c == ')') lines.push_back('\n');
    }
    plans.push_back(parse_plan(lines, path));
  }
  return plans;
}

}  // namespace stap::symbolic::testing
