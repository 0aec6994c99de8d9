#pragma once

// The subcommands of the stap_sim program, one source file each (stap_sim_<name>.cpp). To add one: write
// stap_sim_<name>.cpp with `int <name>_command(const std::vector<std::string>& args)`, declare it here, add it
// to the table below and to the SOURCES of stap_sim in CMakeLists.txt.

#include <string>
#include <vector>

#include "cli.hpp"

namespace stap::apps {

/// `stap_sim sample`: generate scenes for tasks and report generation and rejection rates.
int sample_command(const std::vector<std::string>& args);

/// `stap_sim run`: execute a task's skeleton with heuristic, noisy or given actions and render it.
int run_command(const std::vector<std::string>& args);

/// Every subcommand, in the order `stap_sim --help` lists them.
inline const std::vector<Command>& stap_sim_commands() {
  static const std::vector<Command> commands{
      {"sample", "generate scenes for tasks over a seed range; report rates and rejections", &sample_command},
      {"run", "execute a task's skeleton in the simulator, print each step and render it", &run_command},
  };
  return commands;
}

}  // namespace stap::apps
