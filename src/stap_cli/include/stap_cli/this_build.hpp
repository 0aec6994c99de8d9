#pragma once

// STAP_THIS_BUILD: the stap::cli::BuildInfo of the program being compiled, for Program's constructor.
// "stap_build_info.h" is generated per package at build time by stap_cmake (every stap_add_* target sees it),
// so include this header only in the file with main(): the file recompiles after every commit.

#include "stap_build_info.h"
#include "stap_cli/cli.hpp"

#define STAP_THIS_BUILD (::stap::cli::BuildInfo{STAP_BUILD_GIT_REVISION, STAP_BUILD_TYPE})
