cmake_minimum_required(VERSION 3.16)
project(robot_contract VERSION 0.1.0 LANGUAGES CXX)

# robot_contract: what the executive needs from the server that executes primitives, as an abstract gtest
# suite (include/robot_contract/contract.hpp, installed for a real arm's package to instantiate), and a
# scripted fake robot that passes it beside sim_server (stap_container type robot_contract::ScriptedRobotServer,
# or scripted_robot_main standalone).

find_package(stap_cmake REQUIRED)
find_package(stap_dds REQUIRED)
find_package(stap_sim REQUIRED)
find_package(sim_server REQUIRED)

stap_add_library(robot_contract_components
  SOURCES src/scripted_robot.cpp
  PUBLIC_DEPS stap_dds::stap_dds stap_sim::stap_sim sim_server::sim_server_components
  PCH ${STAP_PCH_DDS})
stap_add_executable(scripted_robot_main SOURCES src/scripted_robot_main.cpp
  LIBS -Wl,--no-as-needed robot_contract_components -Wl,--as-needed)

include(CTest)
stap_add_gtests(SOURCES test/test_contract.cpp test/test_scripted_robot.cpp LIBS robot_contract_components TIMEOUT 120)

stap_install_package(DEPENDENCIES stap_dds stap_sim sim_server)
