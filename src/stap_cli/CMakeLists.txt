cmake_minimum_required(VERSION 3.16)
project(stap_cli VERSION 0.1.0 LANGUAGES CXX)

# The command-line conventions of every STAP program (include/stap_cli/cli.hpp) on CLI11: --help with defaults
# and ranges, --version from the build-time git revision, exit statuses, the shared options. CLI11 is private:
# only src/cli.cpp includes its headers.

find_package(stap_cmake REQUIRED)
find_package(stap_core REQUIRED)
find_package(CLI11 CONFIG REQUIRED)

stap_add_library(stap_cli
  SOURCES src/cli.cpp
  PUBLIC_DEPS stap_core::stap_core
  PRIVATE_DEPS CLI11::CLI11)

include(CTest)
stap_add_gtests(SOURCES test/test_cli.cpp LIBS stap_cli)

stap_install_package(DEPENDENCIES stap_core)
