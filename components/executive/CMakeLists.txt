cmake_minimum_required(VERSION 3.16)
project(executive VERSION 0.1.0 LANGUAGES CXX)

# executive: solve requests from external tools (stap_container type executive::Executive, or executive_main
# standalone). It drives sim_server, planner_server and task_planner_server over DDS and reuses their message
# conversions.

find_package(stap_cmake REQUIRED)
find_package(stap_dds REQUIRED)
find_package(stap_planning REQUIRED)
find_package(stap_render REQUIRED)
find_package(sim_server REQUIRED)
find_package(planner_server REQUIRED)
find_package(task_planner_server REQUIRED)
find_package(perception_server REQUIRED)

stap_add_library(executive_components
  SOURCES src/sim_server_task.cpp src/remote_planner.cpp src/solve_support.cpp src/executive.cpp
          src/solve_v2.cpp src/perception_source.cpp src/journal.cpp src/journal_codec.cpp
  PUBLIC_DEPS stap_dds::stap_dds stap_planning::stap_planning stap_render::stap_render
              sim_server::sim_server_components planner_server::planner_server_components
              task_planner_server::task_planner_server_components perception_server::perception_server_components
  PCH ${STAP_PCH_DDS} <Eigen/Dense> <nlohmann/json.hpp>)
stap_add_executable(executive_main SOURCES src/executive_main.cpp
  LIBS -Wl,--no-as-needed executive_components -Wl,--as-needed)

include(CTest)
stap_add_gtests(SOURCES test/test_executive.cpp test/test_executive_goal.cpp test/test_candidates.cpp
                      test/test_journal.cpp
                LIBS executive_components TIMEOUT 300)
if(BUILD_TESTING)
  foreach(t test_executive test_executive_goal)
    target_compile_definitions(${t} PRIVATE STAP_SOURCE_MODELS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../models")
  endforeach()
endif()

stap_install_package(DEPENDENCIES stap_dds stap_planning stap_render sim_server planner_server task_planner_server
                     perception_server)
