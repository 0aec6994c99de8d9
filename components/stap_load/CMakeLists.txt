cmake_minimum_required(VERSION 3.16)
project(stap_load VERSION 0.1.0 LANGUAGES CXX)

# stap_load: a load generator for the planning graph (launch_scripts/bench_load.sh). The statistics and the
# /proc reading are DDS-free (load_stats); the clients use the project's runtime (stap_dds), so the loopback
# profile applies.

find_package(stap_cmake REQUIRED)
find_package(stap_dds REQUIRED)
find_package(stap_cli REQUIRED)

stap_add_library(load_stats SOURCES src/load_stats.cpp)
stap_add_executable(stap_load
  SOURCES src/main.cpp src/load_run.cpp
  LIBS load_stats stap_dds::stap_dds stap_cli::stap_cli)

include(CTest)
stap_add_gtests(SOURCES test/test_load_stats.cpp LIBS load_stats)

stap_install_package(DEPENDENCIES stap_dds stap_cli)
