#pragma once

// The subcommands of the stap_sim program, one source file each (stap_sim_<name>.cpp). To add one: write
// stap_sim_<name>.cpp with `void add_<name>_command(cli::Command& program)` (it declares the subcommand, its
// options and its action; see stap_cli/cli.hpp), declare it here, call it in stap_sim_main.cpp and add the file
// to the SOURCES of stap_sim in CMakeLists.txt.

#include "stap_cli/cli.hpp"

namespace stap::apps {

/// `stap_sim sample`: generate scenes for tasks and report generation and rejection rates.
void add_sample_command(cli::Command& program);

/// `stap_sim run`: execute a task's skeleton with heuristic, noisy or given actions and render it.
void add_run_command(cli::Command& program);

}  // namespace stap::apps
