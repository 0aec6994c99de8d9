cmake_minimum_required(VERSION 3.16)
project(sim_server VERSION 0.1.0 LANGUAGES CXX)

# sim_server: the ODE tabletop cell as a component (stap_container type sim_server::SimServer, or
# sim_server_main standalone).

find_package(stap_cmake REQUIRED)
find_package(stap_dds REQUIRED)
find_package(stap_sim REQUIRED)

stap_add_library(sim_server_components
  SOURCES src/conversions.cpp src/sim_server.cpp
  PUBLIC_DEPS stap_dds::stap_dds stap_sim::stap_sim
  PCH ${STAP_PCH_DDS})
stap_add_executable(sim_server_main SOURCES src/sim_server_main.cpp
  LIBS -Wl,--no-as-needed sim_server_components -Wl,--as-needed)

include(CTest)
stap_add_gtests(SOURCES test/test_conversions.cpp test/test_sim_server.cpp LIBS sim_server_components TIMEOUT 300)

stap_install_package(DEPENDENCIES stap_dds stap_sim)
