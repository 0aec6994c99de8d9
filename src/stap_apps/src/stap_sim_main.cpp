// stap_sim: `stap_sim <command> [options]`; the commands are in stap_sim_commands.hpp.

#include "cli.hpp"
#include "stap_sim_commands.hpp"

int main(int argc, char** argv) {
  return stap::apps::run_subcommand("stap_sim", stap::apps::stap_sim_commands(), argc, argv);
}
