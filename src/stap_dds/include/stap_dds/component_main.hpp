#pragma once

#include <string>

#include "stap_cli/this_build.hpp"  // STAP_THIS_BUILD: the build of the executable that expands the macro

namespace stap::dds {

/// The whole main() of a component process.
///
/// Standalone (`fixed_type` names the component type):
///     <exe> [--name NAME] [--params FILE] [--domain ID] [--no-activate]
/// Container (`fixed_type` empty): loads each TYPE's library (lib<package>_components.so for
/// "package::Class") and runs all of them in one process on one shared participant:
///     stap_container [--params FILE] [--domain ID] [--no-activate] TYPE[=NAME] ...
/// Both answer --help and --version (`build`) as every STAP program does (stap_cli).
///
/// Components are configured and activated (unless --no-activate), then the process waits for SIGINT or
/// SIGTERM and shuts every component down cleanly. Returns the process exit code (0 on a clean shutdown, 1 when
/// a component failed to start, 2 for bad arguments).
int component_main(int argc, char** argv, const std::string& fixed_type, const cli::BuildInfo& build);

}  // namespace stap::dds

/// Defines main() for a standalone component executable.
#define STAP_COMPONENT_MAIN(type_name) \
  int main(int argc, char** argv) { return ::stap::dds::component_main(argc, argv, type_name, STAP_THIS_BUILD); }
