cmake_minimum_required(VERSION 3.16)
project(stap_symbolic VERSION 0.1.0 LANGUAGES CXX)

find_package(stap_cmake REQUIRED)
find_package(stap_core REQUIRED)
find_package(stap_cli REQUIRED)

# PDDL parsing, grounding, skeleton enumeration, search and validation. No DDS: planners link it directly.
file(GLOB STAP_SYMBOLIC_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
stap_add_library(stap_symbolic
  SOURCES ${STAP_SYMBOLIC_SOURCES}
  PUBLIC_DEPS stap_core::stap_core
  PCH ${STAP_PCH_CORE})

stap_add_executable(stap_symbolic_cli
  SOURCES app/stap_symbolic_main.cpp
  LIBS stap_symbolic stap_cli::stap_cli)
set_target_properties(stap_symbolic_cli PROPERTIES OUTPUT_NAME stap_symbolic)

# The test data (domains, problems, expected results) are read from the source tree.
include(CTest)
file(GLOB STAP_SYMBOLIC_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/test_*.cpp)
stap_add_gtests(SOURCES ${STAP_SYMBOLIC_TESTS} LIBS stap_symbolic TIMEOUT 60)
if(BUILD_TESTING)
  foreach(source ${STAP_SYMBOLIC_TESTS})
    get_filename_component(test_name ${source} NAME_WE)
    target_compile_definitions(${test_name} PRIVATE
      STAP_SYMBOLIC_DATA="${CMAKE_CURRENT_SOURCE_DIR}/test/data"
      STAP_SYMBOLIC_CLI="$<TARGET_FILE:stap_symbolic_cli>")
    add_dependencies(${test_name} stap_symbolic_cli)
  endforeach()
endif()

stap_add_benchmark(bench_symbolic SOURCES bench/bench_symbolic.cpp LIBS stap_symbolic)
target_compile_definitions(bench_symbolic PRIVATE STAP_SYMBOLIC_DATA="${CMAKE_CURRENT_SOURCE_DIR}/test/data")

stap_install_package(DEPENDENCIES stap_core)
