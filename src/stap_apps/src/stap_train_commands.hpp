#pragma once

// The subcommands of the stap_train program (one source file each, stap_train_<name>.cpp), in the pattern
// of stap_sim_commands.hpp.

#include <string>
#include <vector>

namespace stap::apps {

/// A subcommand: its arguments are everything after the subcommand name. Returns the exit status
/// (0 success, 1 failure, 2 bad usage).
struct TrainCommand {
  const char* name;
  const char* summary;
  int (*run)(const std::vector<std::string>& args);
};

/// `stap_train skill NAME`: SAC on a skill's training distribution, resumable, writes models/<skill>/.
int skill_command(const std::vector<std::string>& args);

inline const std::vector<TrainCommand>& stap_train_commands() {
  static const std::vector<TrainCommand> commands{
      {"skill", "train a skill's policy and Q-functions with SAC (resumable)", &skill_command},
  };
  return commands;
}

}  // namespace stap::apps
