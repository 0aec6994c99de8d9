// stap_train: training of the learned models. `stap_train <command> [options]`; see stap_train_commands.hpp.

#include <algorithm>
#include <iostream>
#include <string>
#include <vector>

#include "stap_train_commands.hpp"

namespace {

void usage(std::ostream& out) {
  out << "usage: stap_train <command> [options]\n\ncommands:\n";
  for (const stap::apps::TrainCommand& c : stap::apps::stap_train_commands()) {
    out << "  " << c.name << std::string(10 - std::min<std::size_t>(9, std::string(c.name).size()), ' ') << c.summary
        << "\n";
  }
  out << "\n`stap_train <command> --help` describes a command's options.\n";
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
  for (const stap::apps::TrainCommand& c : stap::apps::stap_train_commands()) {
    if (args[0] == c.name) return c.run(std::vector<std::string>(args.begin() + 1, args.end()));
  }
  std::cerr << "stap_train: unknown command '" << args[0] << "'\n\n";
  usage(std::cerr);
  return 2;
}
