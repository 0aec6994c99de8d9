cmake_minimum_required(VERSION 3.16)
project(stapctl VERSION 0.1.0 LANGUAGES CXX)

# stapctl: list components and topics, echo topics, call services, get/set parameters, change lifecycle states.

find_package(stap_cmake REQUIRED)
find_package(stap_dds REQUIRED)
find_package(stap_cli REQUIRED)

stap_add_executable(stapctl
  SOURCES src/main.cpp src/graph.cpp src/generic_endpoint.cpp src/solve.cpp src/component_topics.cpp
  LIBS stap_dds::stap_dds stap_cli::stap_cli ${CMAKE_DL_LIBS})

# Bash completion (commands, options, and component, service and topic names from the live graph).
install(FILES completion/stapctl.bash DESTINATION share/bash-completion/completions RENAME stapctl)
