// PDDL (config/pddl, and the domain_text / problem_text of task_planner/enumerate requests): the input is a
// domain, a separator line, then a problem of it. Refusals are stap::symbolic::PddlError naming
// file:line:column. Grounding is left out: its size grows with the problem, and it is planning, not decoding.

#include "fuzz_support.hpp"
#include "stap_symbolic/errors.hpp"
#include "stap_symbolic/parser.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto parts = stap::fuzz::split_parts(std::string_view(reinterpret_cast<const char*>(data), size), 2);
  try {
    const stap::symbolic::Domain domain = stap::symbolic::parse_domain(parts[0], "fuzz.pddl");
    if (parts.size() > 1) (void)stap::symbolic::parse_problem(parts[1], domain, "fuzz_problem.pddl");
  } catch (const stap::symbolic::PddlError& e) {
    stap::fuzz::refused(e);
  }
  return 0;
}
