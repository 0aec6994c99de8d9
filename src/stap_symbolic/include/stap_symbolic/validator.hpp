#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "stap_symbolic/task.hpp"

namespace stap::symbolic {

/// One step of a plan as written: an action name and object names.
struct PlanStep {
  std::string action;
  std::vector<std::string> arguments;
};

/// Reads a plan: one action a line, `pick(hook, table)` or `(pick hook table)`; blank lines, lines starting
/// with `;` (Fast Downward's cost line) and a leading step number (`1:`, `1.`) are skipped. Throws
/// PlanFormatError "file:line: ..." for anything else.
std::vector<PlanStep> parse_plan(std::string_view text, const std::string& file = "<plan>");

/// The ground actions of a plan; throws PlanFormatError for an unknown action or object or a wrong arity.
/// A type-correct step whose precondition is false by static facts has no ground action: -1.
std::vector<int> resolve_plan(const GroundTask& task, const std::vector<PlanStep>& plan);

struct ValidationResult {
  bool valid = false;
  int failed_step = -1;  ///< 0-based step whose precondition failed; -1: none (or the goal failed)
  std::string message;   ///< "step 2 pull(red_box, hook): precondition (inhand hook) is false", ...
  State final_state;     ///< the state after the last step executed
};

/// Applies the plan from the initial state and checks the goal. The message names the first failing
/// conjunct of the first failing precondition (or of the goal), with the step's objects substituted.
ValidationResult validate(const GroundTask& task, const std::vector<PlanStep>& plan);
ValidationResult validate(const GroundTask& task, const std::vector<int>& plan);

/// `pick(hook, table)` for each step, one a line.
std::string format_plan(const GroundTask& task, const std::vector<int>& plan);
std::vector<PlanStep> to_steps(const GroundTask& task, const std::vector<int>& plan);

}  // namespace stap::symbolic
