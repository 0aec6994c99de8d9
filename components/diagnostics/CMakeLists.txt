cmake_minimum_required(VERSION 3.16)
project(diagnostics VERSION 0.1.0 LANGUAGES CXX)

# Diagnostics components: EchoServer and Relay. Loaded by stap_container as diagnostics::EchoServer and
# diagnostics::Relay (from libdiagnostics_components.so), or run standalone as echo_server_main / relay_main.

find_package(stap_cmake REQUIRED)
find_package(stap_dds REQUIRED)

stap_add_library(diagnostics_components
  SOURCES src/echo_server.cpp src/relay.cpp
  PUBLIC_DEPS stap_dds::stap_dds
  PCH ${STAP_PCH_DDS})
# The registration lives in static initialisers; keep the library linked into the mains even though they
# reference no symbol of it.
stap_add_executable(echo_server_main SOURCES src/echo_server_main.cpp
  LIBS -Wl,--no-as-needed diagnostics_components -Wl,--as-needed)
stap_add_executable(relay_main SOURCES src/relay_main.cpp
  LIBS -Wl,--no-as-needed diagnostics_components -Wl,--as-needed)

include(CTest)
stap_add_gtests(SOURCES test/test_diagnostics.cpp LIBS diagnostics_components)

stap_install_package(DEPENDENCIES stap_dds)
