// stap_symbolic enumerate|plan|validate --domain D --problem P ...: the PDDL task planner from the shell.
// Exit status: 0 found (a skeleton, a plan, a valid plan), 1 none (or an invalid plan), 2 bad input.
#include <chrono>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iostream>
#include <sstream>

#include "stap_cli/this_build.hpp"
#include "stap_symbolic/enumerator.hpp"
#include "stap_symbolic/parser.hpp"
#include "stap_symbolic/search.hpp"
#include "stap_symbolic/validator.hpp"

namespace {

using namespace stap::symbolic;
using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

struct Inputs {
  std::string domain, problem;
};

GroundTask load(const Inputs& in) {
  Domain d = load_domain(in.domain);
  Problem p = load_problem(in.problem, d);
  return ground(d, p);
}

int enumerate(const Inputs& in, const EnumeratorOptions& options, std::uint64_t max_skeletons) {
  auto start = Clock::now();
  GroundTask task = load(in);
  SkeletonEnumerator enumerator(task, options);
  std::vector<int> skeleton;
  std::uint64_t count = 0;
  EnumerationStatus status = EnumerationStatus::Found;
  while ((max_skeletons == 0 || count < max_skeletons) &&
         (status = enumerator.next(skeleton)) == EnumerationStatus::Found) {
    std::printf("skeleton %llu (%zu actions):\n", static_cast<unsigned long long>(++count), skeleton.size());
    for (int a : skeleton) std::printf("  %s\n", task.action_name(a).c_str());
  }
  const char* why = status == EnumerationStatus::Found ? "stopped at --max-skeletons" : to_string(status);
  std::printf("; %llu skeleton(s) of at most %d actions (%s), %zu nodes, %.2f ms\n", static_cast<unsigned long long>(count), options.max_depth, why,
              enumerator.generated(), ms_since(start));
  return count > 0 ? 0 : 1;
}

int plan(const Inputs& in, const SearchOptions& options) {
  auto start = Clock::now();
  GroundTask task = load(in);
  SearchResult r = astar(task, options);
  const char* search = options.heuristic == Heuristic::Blind ? "blind A*" : "h_add A*";
  if (r.status != SearchStatus::Found) {
    std::printf("; no plan (%s, %s): %zu states expanded, %.2f ms\n", search, to_string(r.status), r.expanded, ms_since(start));
    return 1;
  }
  std::fputs(format_plan(task, r.plan).c_str(), stdout);
  std::printf("; %zu actions%s (%s): %zu states expanded, %.2f ms\n", r.plan.size(),
              options.heuristic == Heuristic::Blind ? ", optimal" : "", search, r.expanded, ms_since(start));
  return 0;
}

int validate_file(const Inputs& in, const std::string& plan_path) {
  GroundTask task = load(in);
  std::ifstream file(plan_path, std::ios::binary);
  if (!file) throw PlanFormatError(plan_path + ": cannot read the file");
  std::ostringstream text;
  text << file.rdbuf();
  ValidationResult r = validate(task, parse_plan(text.str(), plan_path));
  std::printf("%s%s\n", r.valid ? "" : "invalid: ", r.message.c_str());
  return r.valid ? 0 : 1;
}

}  // namespace

/// Runs a command body: the library's typed errors (bad PDDL, a bad plan file) are bad input, exit 2.
int guarded(const std::function<int()>& body) {
  try {
    return body();
  } catch (const stap::InvalidArgumentError& e) {
    std::cerr << "stap_symbolic: " << e.what() << "\n";
    return stap::cli::kExitUsage;
  }
}

int main(int argc, char** argv) {
  stap::cli::Program program("stap_symbolic",
                             "PDDL task planning for STAP: plan skeletons (the reference's enumeration), single plans, "
                             "validation. Exit status: 0 found, 1 none, 2 bad input.",
                             STAP_THIS_BUILD);
  Inputs in;
  auto add_inputs = [&](stap::cli::Command& c) {
    c.option("--domain", in.domain, "PDDL domain file").required().existing_file();
    c.option("--problem", in.problem, "PDDL problem file").required().existing_file();
  };

  EnumeratorOptions enum_options;
  std::uint64_t max_skeletons = 0;
  stap::cli::Command& enumerate_cmd =
      program.subcommand("enumerate", "every loopless skeleton reaching the goal, shortest first");
  add_inputs(enumerate_cmd);
  enumerate_cmd.option("--max-depth", enum_options.max_depth, "at most this many actions").range(0, 1000);
  enumerate_cmd.option("--timeout", enum_options.timeout_s, "seconds per skeleton (0: none)").range(0, 1e9);
  enumerate_cmd.option("--deadline", enum_options.deadline_s, "seconds in all (0: none)").range(0, 1e9);
  enumerate_cmd.option("--max-skeletons", max_skeletons, "stop after this many (0: all)");
  enumerate_cmd.action([&] { return guarded([&] { return enumerate(in, enum_options, max_skeletons); }); });

  SearchOptions search_options;
  std::string search = "blind";
  stap::cli::Command& plan_cmd = program.subcommand("plan", "one plan: optimal (blind A*) or fast (h_add A*)");
  add_inputs(plan_cmd);
  plan_cmd.option("--search", search, "blind (optimal) or hadd").choices({"blind", "hadd"});
  plan_cmd.option("--timeout", search_options.timeout_s, "seconds (0: none)").range(0, 1e9);
  plan_cmd.action([&] {
    search_options.heuristic = search == "hadd" ? Heuristic::Add : Heuristic::Blind;
    return guarded([&] { return plan(in, search_options); });
  });

  std::string plan_path;
  stap::cli::Command& validate_cmd =
      program.subcommand("validate", "apply a plan and check the goal; names the first failure");
  add_inputs(validate_cmd);
  validate_cmd.option("--plan", plan_path, "plan file: 'name(arg, arg)' or '(name arg arg)' per line").required();
  validate_cmd.action([&] { return guarded([&] { return validate_file(in, plan_path); }); });
  return program.run(argc, argv);
}
