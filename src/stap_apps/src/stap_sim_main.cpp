// stap_sim: `stap_sim <command> [options]`; the commands are in stap_sim_commands.hpp.

#include "stap_cli/this_build.hpp"
#include "stap_sim_commands.hpp"

int main(int argc, char** argv) {
  stap::cli::Program program("stap_sim", "Scenes and tasks in the simulated cell.", STAP_THIS_BUILD);
  stap::apps::add_sample_command(program);
  stap::apps::add_run_command(program);
  return program.run(argc, argv);
}
