// stap_eval: `stap_eval <command> [options]`; the commands are in stap_eval_commands.hpp.

#include "cli.hpp"
#include "stap_eval_commands.hpp"

int main(int argc, char** argv) {
  return stap::apps::run_subcommand("stap_eval", stap::apps::stap_eval_commands(), argc, argv);
}
