#pragma once

// The subcommands of the stap_eval program (one source file each, stap_eval_<name>.cpp), in the pattern of
// stap_sim_commands.hpp.

#include "stap_cli/cli.hpp"

namespace stap::apps {

/// `stap_eval run`: tasks × methods × instances as shards over worker processes, resumable; then the merge.
void add_eval_run_command(cli::Command& program);
/// `stap_eval shard --out DIR`: one shard in this process (idempotent, installed atomically).
void add_eval_shard_command(cli::Command& program);
/// `stap_eval merge DIR... --out OUT`: the canonical result of shards (rows, summary, charts).
void add_eval_merge_command(cli::Command& program);
/// `stap_eval report DIR`: summary CSV, markdown table and bar charts from DIR's episode rows.
void add_eval_report_command(cli::Command& program);
/// `stap_eval tamp --out DIR`: TAMP problems from their goals (tamp_evaluation.hpp), resumable, sharded by files.
void add_eval_tamp_command(cli::Command& program);

}  // namespace stap::apps
