#pragma once

// The subcommands of the stap_eval program (one source file each, stap_eval_<name>.cpp), in the pattern of
// stap_sim_commands.hpp.

#include "stap_cli/cli.hpp"

namespace stap::apps {

/// `stap_eval run`: tasks × methods × instances, resumable, over worker processes; then the report.
void add_eval_run_command(cli::Command& program);
/// `stap_eval report DIR`: summary CSV, markdown table and bar charts from DIR's episode rows.
void add_eval_report_command(cli::Command& program);

}  // namespace stap::apps
