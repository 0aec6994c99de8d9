// stap_train: `stap_train <command> [options]`; the commands are in stap_train_commands.hpp.

#include "cli.hpp"
#include "stap_train_commands.hpp"

int main(int argc, char** argv) {
  return stap::apps::run_subcommand("stap_train", stap::apps::stap_train_commands(), argc, argv);
}
