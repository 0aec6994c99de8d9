#pragma once

// stapctl solve: a task through <executive>/solve (the first version of the pair, whose output the demo
// shows), or a goal (--goal, --problem) through <executive>/solve_v2, which also prints every candidate
// skeleton with its predicted success and which won.

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

namespace stapctl {

struct SolveOptions {
  std::string task, problem, goal, pddl_domain, method, preset, render_directory, executive = "executive";
  std::uint64_t seed = 0;
  long budget = 0;
  int max_depth = 0, max_skeletons = 0;
  bool plan_only = false, open_loop = false;
  int domain_id = 0;
  std::optional<std::chrono::milliseconds> plan_timeout;  ///< --timeout: every plan's time limit
  /// --resend-after-restart: after UNAVAILABLE or TIMEOUT, wait this long for the executive to be active again
  /// and resend the request with the same header (resend.hpp); zero: never.
  std::chrono::milliseconds resend_after_restart{0};
};

/// Exit status: 0 when the executive answered, 1 for an error status or no answer, 2 for bad usage.
int run_solve(const SolveOptions& options);

}  // namespace stapctl
