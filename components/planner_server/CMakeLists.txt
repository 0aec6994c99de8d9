cmake_minimum_required(VERSION 3.16)
project(planner_server VERSION 0.1.0 LANGUAGES CXX)

# planner_server: STAP planning as a component (stap_container type planner_server::PlannerServer, or
# planner_server_main standalone). The message conversions of sim_server (snapshots) and skill_server (states
# as the networks see them) are reused, not copied.

find_package(stap_cmake REQUIRED)
find_package(stap_dds REQUIRED)
find_package(stap_planning REQUIRED)
find_package(sim_server REQUIRED)
find_package(skill_server REQUIRED)

stap_add_library(planner_server_components
  SOURCES src/conversions.cpp src/skill_server_models.cpp src/planning_service.cpp src/planner_server.cpp
  PUBLIC_DEPS stap_dds::stap_dds stap_planning::stap_planning sim_server::sim_server_components
              skill_server::skill_server_components
  PCH ${STAP_PCH_DDS} <Eigen/Dense> <nlohmann/json.hpp>)
stap_add_executable(planner_server_main SOURCES src/planner_server_main.cpp
  LIBS -Wl,--no-as-needed planner_server_components -Wl,--as-needed)

include(CTest)
stap_add_gtests(SOURCES test/test_planner_server.cpp LIBS planner_server_components TIMEOUT 300)
if(BUILD_TESTING)
  target_compile_definitions(test_planner_server PRIVATE
    STAP_SOURCE_MODELS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../models")
endif()

stap_install_package(DEPENDENCIES stap_dds stap_planning sim_server skill_server)
