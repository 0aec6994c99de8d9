// stap_train: `stap_train <command> [options]`; the commands are in stap_train_commands.hpp.

#include "stap_cli/this_build.hpp"
#include "stap_train_commands.hpp"

int main(int argc, char** argv) {
  stap::cli::Program program("stap_train", "Training of the learned skills: SAC, dynamics, uncertainty, datasets.",
                             STAP_THIS_BUILD);
  stap::apps::add_skill_command(program);
  stap::apps::add_dynamics_command(program);
  stap::apps::add_uncertainty_command(program);
  stap::apps::add_critic_command(program);
  stap::apps::add_actor_command(program);
  return program.run(argc, argv);
}
