cmake_minimum_required(VERSION 3.16)
project(stap_apps VERSION 0.1.0 LANGUAGES CXX)

# Command-line programs. Each program is a main.cpp that dispatches to one source file per subcommand
# (src/<program>_<subcommand>.cpp), declared in src/<program>_commands.hpp.

find_package(stap_cmake REQUIRED)
find_package(stap_core REQUIRED)
find_package(stap_sim REQUIRED)
find_package(stap_render REQUIRED)

# stap_sim: `stap_sim sample ...` (scene generation), `stap_sim run ...` (execute and render a task).
stap_add_executable(stap_sim
  SOURCES src/stap_sim_main.cpp src/stap_sim_sample.cpp src/stap_sim_run.cpp src/cli.cpp
  LIBS stap_sim::stap_sim stap_render::stap_render stap_core::stap_core)

include(CTest)
if(BUILD_TESTING)
  # Smoke tests of the CLI: a short seed range succeeds; a bad task name and bad usage fail.
  add_test(NAME stap_sim_sample_smoke COMMAND stap_sim sample --task hook_reach_1 --seeds 0:3)
  add_test(NAME stap_sim_sample_unknown_task COMMAND stap_sim sample --task no_such_task --seeds 0:1)
  set_tests_properties(stap_sim_sample_unknown_task PROPERTIES WILL_FAIL TRUE)
  add_test(NAME stap_sim_bad_usage COMMAND stap_sim sample --seeds 5:2 --task hook_reach_1)
  set_tests_properties(stap_sim_bad_usage PROPERTIES WILL_FAIL TRUE)
  set_tests_properties(stap_sim_sample_smoke PROPERTIES TIMEOUT 120)
  add_test(NAME stap_sim_sample_unsatisfiable
    COMMAND stap_sim sample --task ${CMAKE_CURRENT_SOURCE_DIR}/test/unsatisfiable.yaml --seeds 0:2 --max-attempts 5)
  set_tests_properties(stap_sim_sample_unsatisfiable PROPERTIES
    PASS_REGULAR_EXPRESSION "FAILED: task 'unsatisfiable', seed 0: .*free\\(blue_box\\) in 5 attempts.*1 of 1 tasks had failing seeds")
  # Hook Reach 1 with heuristic actions renders the initial scene, one PNG per step and the overview.
  add_test(NAME stap_sim_run_renders_hook_reach
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test/run_renders.sh $<TARGET_FILE:stap_sim> ${CMAKE_CURRENT_BINARY_DIR}/run_out)
  set_tests_properties(stap_sim_run_renders_hook_reach PROPERTIES TIMEOUT 120)
endif()
