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
  std::string parameter_file;
  int domain_id = -1;
  bool activate = true;
  std::vector<std::pair<std::string, std::string>> components;  // type, name ("" = default)
};

void usage(const std::string& program, bool container) {
  if (container) {
    std::cerr << "usage: " << program << " [--params FILE] [--domain ID] [--no-activate] TYPE[=NAME] ...\n"
              << "  TYPE is package::Class, loaded from lib<package>_components.so\n";
  } else {
    std::cerr << "usage: " << program << " [--name NAME] [--params FILE] [--domain ID] [--no-activate]\n";
  }
}

bool parse(int argc, char** argv, const std::string& fixed_type, Arguments& out) {
  std::string name;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(arg + " needs a value");
      return argv[++i];
    };
    if (arg == "--params") {
      out.parameter_file = value();
    } else if (arg == "--domain") {
      const std::string text = value();
      char* end = nullptr;
      out.domain_id = static_cast<int>(std::strtol(text.c_str(), &end, 10));
      if (*end != '\0' || out.domain_id < 0 || out.domain_id > 232) {
        throw std::invalid_argument("--domain needs an integer from 0 to 232, got '" + text + "'");
      }
    } else if (arg == "--no-activate") {
      out.activate = false;
    } else if (arg == "--name" && !fixed_type.empty()) {
      name = value();
    } else if (arg == "-h" || arg == "--help") {
      return false;
    } else if (!arg.empty() && arg[0] != '-' && fixed_type.empty()) {
      const auto equals = arg.find('=');
      out.components.emplace_back(arg.substr(0, equals), equals == std::string::npos ? "" : arg.substr(equals + 1));
    } else {
      throw std::invalid_argument("unknown argument '" + arg + "'");
    }
  }
  if (!fixed_type.empty()) out.components.emplace_back(fixed_type, name);
  if (out.components.empty()) throw std::invalid_argument("no component to run");
  return true;
}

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

}  // namespace

int component_main(int argc, char** argv, const std::string& fixed_type) {
  const std::string program = argv[0];
  Arguments args;
  try {
    if (!parse(argc, argv, fixed_type, args)) {
      usage(program, fixed_type.empty());
      return 0;
    }
    for (const auto& component : args.components) load_library_for(component.first);
  } catch (const std::exception& e) {
    std::cerr << program << ": " << e.what() << "\n";
    usage(program, fixed_type.empty());
    return 2;
  }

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
    if (args.activate) {
      for (auto& component : components) component->bring_up();
    }
    std::string names;
    for (const auto& component : components) names += " " + component->name();
    std::printf("%s: %s:%s\n", program.c_str(), args.activate ? "active" : "unconfigured", names.c_str());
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

}  // namespace stap::dds
