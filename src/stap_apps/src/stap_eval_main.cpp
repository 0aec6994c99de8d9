// stap_eval: `stap_eval <command> [options]`; the commands are in stap_eval_commands.hpp.

#include "stap_cli/this_build.hpp"
#include "stap_eval_commands.hpp"

int main(int argc, char** argv) {
  stap::cli::Program program("stap_eval", "The planning evaluation: planners on tasks, and its report.",
                             STAP_THIS_BUILD);
  stap::apps::add_eval_run_command(program);
  stap::apps::add_eval_shard_command(program);
  stap::apps::add_eval_merge_command(program);
  stap::apps::add_eval_report_command(program);
  stap::apps::add_eval_tamp_command(program);
  return program.run(argc, argv);
}
