#pragma once

// The subcommands of the stap_train program (one source file each, stap_train_<name>.cpp), in the pattern
// of stap_sim_commands.hpp: `void add_<name>_command(cli::Command& program)` declares the subcommand, its
// options and its action.

#include "stap_cli/cli.hpp"

namespace stap::apps {

/// `stap_train skill NAME`: SAC on a skill's training distribution, resumable, writes models/<skill>/.
void add_skill_command(cli::Command& program);
/// `stap_train dynamics NAME`: the skill's dynamics model from its replay buffer, installs models/<skill>/dynamics.*.
void add_dynamics_command(cli::Command& program);
/// `stap_train uncertainty NAME --method ensemble|scod`: the critic ensemble or the SCOD factor cache.
void add_uncertainty_command(cli::Command& program);
/// `stap_train critic PRIMITIVE --data DIR`: the dataset pipeline's 8-head critic from the shards.
void add_critic_command(cli::Command& program);
/// `stap_train actor PRIMITIVE --data DIR`: the dataset pipeline's actor against the frozen critic.
void add_actor_command(cli::Command& program);

}  // namespace stap::apps
