cmake_minimum_required(VERSION 3.16)
project(motion_server VERSION 0.1.0 LANGUAGES CXX)

# motion_server: transit paths for external callers (stap_container type motion_server::MotionServer, or
# motion_server_main standalone).

find_package(stap_cmake REQUIRED)
find_package(stap_dds REQUIRED)
find_package(stap_motion REQUIRED)
find_package(stap_cli REQUIRED)

stap_add_library(motion_server_components
  SOURCES src/transit_service.cpp src/motion_server.cpp
  PUBLIC_DEPS stap_dds::stap_dds stap_motion::stap_motion
  PCH ${STAP_PCH_DDS})
# The registration lives in static initialisers; keep the library linked into the main.
stap_add_executable(motion_server_main SOURCES src/motion_server_main.cpp
  LIBS -Wl,--no-as-needed motion_server_components -Wl,--as-needed)

# `transit_render_demo [OUTDIR]`: a path planned around a wall, drawn with stap_render (built when it is found).
find_package(stap_render QUIET)
if(stap_render_FOUND)
  stap_add_executable(transit_render_demo SOURCES demo/transit_render_demo.cpp
    LIBS stap_render::stap_render stap_motion::stap_motion stap_cli::stap_cli)
else()
  message(STATUS "stap_render not found: transit_render_demo is not built")
endif()

include(CTest)
stap_add_gtests(SOURCES test/test_transit_service.cpp test/test_motion_server.cpp LIBS motion_server_components
  TIMEOUT 300)

stap_install_package(DEPENDENCIES stap_dds stap_motion)
