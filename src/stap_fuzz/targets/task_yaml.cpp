// Task files (config/tasks, sim/reset's task_yaml) and TAMP problems (config/pddl/*.yaml): the input is the
// YAML text, parsed both ways. Refusals are stap::sim::TaskSpecError (an InvalidArgumentError) naming the line.

#include "fuzz_support.hpp"
#include "stap_core/errors.hpp"
#include "stap_sim/task_spec.hpp"
#include "task_planner_server/pddl_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)stap::sim::parse_task_spec(text, "fuzz");
  } catch (const stap::InvalidArgumentError& e) {
    stap::fuzz::refused(e);
  }
  try {
    (void)task_planner_server::parse_tamp_problem(text, "fuzz");
  } catch (const stap::InvalidArgumentError& e) {
    stap::fuzz::refused(e);
  }
  return 0;
}
