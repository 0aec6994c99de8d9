#pragma once

// The subcommands of the stap_train program (one source file each, stap_train_<name>.cpp), in the pattern
// of stap_sim_commands.hpp.

#include <string>
#include <vector>

#include "cli.hpp"

namespace stap::apps {

/// `stap_train skill NAME`: SAC on a skill's training distribution, resumable, writes models/<skill>/.
int skill_command(const std::vector<std::string>& args);
/// `stap_train dynamics NAME`: the skill's dynamics model from its replay buffer, installs models/<skill>/dynamics.*.
int dynamics_command(const std::vector<std::string>& args);
/// `stap_train uncertainty NAME --method ensemble|scod`: the critic ensemble or the SCOD factor cache.
int uncertainty_command(const std::vector<std::string>& args);

inline const std::vector<Command>& stap_train_commands() {
  static const std::vector<Command> commands{
      {"skill", "train a skill's policy and Q-functions with SAC (resumable)", &skill_command},
      {"dynamics", "train a skill's dynamics model from its replay buffer (resumable)", &dynamics_command},
      {"uncertainty", "train a skill's critic ensemble or fit its SCOD factors", &uncertainty_command},
  };
  return commands;
}

}  // namespace stap::apps
