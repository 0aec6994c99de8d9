#pragma once

// The subcommands of the stap_eval program (one source file each, stap_eval_<name>.cpp).

#include <string>
#include <vector>

#include "cli.hpp"

namespace stap::apps {

/// `stap_eval run`: tasks × methods × instances, resumable, over worker processes; then the report.
int eval_run_command(const std::vector<std::string>& args);
/// `stap_eval report DIR`: summary CSV, markdown table and bar charts from DIR's episode rows.
int eval_report_command(const std::vector<std::string>& args);

inline const std::vector<Command>& stap_eval_commands() {
  static const std::vector<Command> commands{
      {"run", "evaluate planners on tasks (resumable, parallel), then write the report", &eval_run_command},
      {"report", "summarise the episodes of an evaluation directory (CSV, markdown, PNG)", &eval_report_command},
  };
  return commands;
}

}  // namespace stap::apps
