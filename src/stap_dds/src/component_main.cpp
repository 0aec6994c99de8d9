#include "stap_dds/component_main.hpp"

#include <dlfcn.h>
#include <signal.h>

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <vector>

#include "stap_dds/component_registry.hpp"

namespace stap::dds {

namespace {

struct Arguments {
  std::string name;
  std::string parameter_file;
  int domain_id = 0;
  bool no_activate = false;
  std::vector<std::string> types;                                  // container: TYPE[=NAME] ...
  std::vector<std::pair<std::string, std::string>> components;  // type, name ("" = default)
};

// Loads the library that defines `type` unless it is already registered (linked in).
void load_library_for(const std::string& type) {
  if (find_component_type(type)) return;
  const auto separator = type.find("::");
  if (separator == std::string::npos) {
    throw std::invalid_argument("component type '" + type + "' is not of the form package::Class");
  }
  const std::string library = "lib" + type.substr(0, separator) + "_components.so";
  if (dlopen(library.c_str(), RTLD_NOW | RTLD_GLOBAL) == nullptr) {
    throw std::invalid_argument("cannot load " + library + " for '" + type + "': " + dlerror());
  }
  if (!find_component_type(type)) {
    std::string known;
    for (const auto& t : registered_component_types()) known += " " + t;
    throw std::invalid_argument(library + " does not define component type '" + type + "' (it has:" + known + ")");
  }
}

int run_components(const std::string& program, const std::string& fixed_type, const Arguments& args);

}  // namespace

int component_main(int argc, char** argv, const std::string& fixed_type, const cli::BuildInfo& build) {
  const bool container = fixed_type.empty();
  const std::string invoked = argv[0];
  const std::string program_name = container ? "stap_container" : invoked.substr(invoked.rfind('/') + 1);
  cli::Program program(program_name,
                       container ? "Runs several components in one process (one shared DDS participant)."
                                 : "Runs component " + fixed_type + " in its own process.",
                       build);
  Arguments args;
  if (container) {
    program.option("TYPE", args.types, "package::Class (from lib<package>_components.so), optionally =NAME")
        .required()
        .value_name("TYPE[=NAME]");
  } else {
    const ComponentTypeInfo* info = find_component_type(fixed_type);
    if (info != nullptr) args.name = info->default_name;
    program.option("--name", args.name, "component name (its services are <name>/...)");
  }
  program.params(args.parameter_file);
  program.domain(args.domain_id);
  program.flag("--no-activate", args.no_activate, "stay unconfigured until told (stapctl lifecycle set NAME ...)");
  program.footer("SIGINT or SIGTERM shuts every component down cleanly. Exit status: 0 on a clean shutdown, 1 when "
                 "a component\nfailed to start, 2 for bad usage.");
  program.action([&] {
    if (container) {
      for (const std::string& t : args.types) {
        const auto equals = t.find('=');
        args.components.emplace_back(t.substr(0, equals), equals == std::string::npos ? "" : t.substr(equals + 1));
      }
    } else {
      args.components.emplace_back(fixed_type, args.name);
    }
    try {
      for (const auto& component : args.components) load_library_for(component.first);
    } catch (const std::exception& e) {
      throw cli::UsageError(e.what());  // an unknown type or library is bad usage
    }
    return run_components(program_name, fixed_type, args);
  });
  return program.run(argc, argv);
}

namespace {

int run_components(const std::string& program, const std::string& fixed_type, const Arguments& args) {
  // Block the shutdown signals before any thread exists (DDS starts its own), so that only sigwait below
  // receives them and every component is shut down from this thread.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  std::vector<std::unique_ptr<Component>> components;
  int exit_code = 0;
  try {
    ParticipantOptions participant_options;
    participant_options.domain_id = args.domain_id;
    std::shared_ptr<Participant> shared;
    if (fixed_type.empty()) {
      participant_options.name = "stap_container";
      shared = std::make_shared<Participant>(participant_options);
    }
    for (const auto& [type, name] : args.components) {
      const ComponentTypeInfo* info = find_component_type(type);
      ComponentOptions options;
      options.name = name.empty() ? info->default_name : name;
      options.parameter_file = args.parameter_file;
      options.participant_options = participant_options;
      options.participant = shared;
      components.push_back(info->factory(std::move(options)));
    }
    if (!args.no_activate) {
      for (auto& component : components) component->bring_up();
    }
    std::string names;
    for (const auto& component : components) names += " " + component->name();
    std::printf("%s: %s:%s\n", program.c_str(), args.no_activate ? "unconfigured" : "active", names.c_str());
    std::fflush(stdout);

    int received = 0;
    sigwait(&signals, &received);
    std::fprintf(stderr, "%s: %s received, shutting down\n", program.c_str(), received == SIGINT ? "SIGINT" : "SIGTERM");
  } catch (const std::exception& e) {
    std::cerr << program << ": " << e.what() << "\n";
    exit_code = 1;
  }
  // Shut down in reverse order of creation, then destroy (the shared participant goes last).
  for (auto it = components.rbegin(); it != components.rend(); ++it) (*it)->shut_down();
  while (!components.empty()) components.pop_back();
  if (exit_code == 0) std::printf("%s: shut down cleanly\n", program.c_str());
  return exit_code;
}

}  // namespace

}  // namespace stap::dds
