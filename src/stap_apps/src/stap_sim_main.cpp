// stap_sim: the simulator's command-line program. `stap_sim <command> [options]`; see stap_sim_commands.hpp.

#include <iostream>
#include <string>
#include <vector>

#include "stap_sim_commands.hpp"

namespace {

void usage(std::ostream& out) {
  out << "usage: stap_sim <command> [options]\n\ncommands:\n";
  for (const stap::apps::Command& c : stap::apps::stap_sim_commands()) {
    out << "  " << c.name << std::string(10 - std::min<std::size_t>(9, std::string(c.name).size()), ' ') << c.summary
        << "\n";
  }
  out << "\n`stap_sim <command> --help` describes a command's options.\n";
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) {
    usage(std::cerr);
    return 2;
  }
  if (args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    usage(std::cout);
    return 0;
  }
  for (const stap::apps::Command& c : stap::apps::stap_sim_commands()) {
    if (args[0] == c.name) return c.run(std::vector<std::string>(args.begin() + 1, args.end()));
  }
  std::cerr << "stap_sim: unknown command '" << args[0] << "'\n\n";
  usage(std::cerr);
  return 2;
}
