cmake_minimum_required(VERSION 3.16)
project(stap_motion VERSION 0.1.0 LANGUAGES CXX)

find_package(stap_cmake REQUIRED)
find_package(stap_core REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# Collision checking uses ODE's colliders and transit planning uses OMPL; both stay PRIVATE (no public header
# includes them). ODE ships pkg-config only; OMPL 1.5.2 gives CMake variables, no imported target, and its
# ompl.pc is broken for C++17 (debian_stack.md §4, §5).
find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
pkg_get_variable(ODE_PRECISION ode precision)
find_package(ompl REQUIRED)

file(GLOB STAP_MOTION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
stap_add_library(stap_motion
  SOURCES ${STAP_MOTION_SOURCES}
  PUBLIC_DEPS stap_core::stap_core Eigen3::Eigen
  PRIVATE_DEPS PkgConfig::ODE ${OMPL_LIBRARIES}
  PCH ${STAP_PCH_CORE})
target_include_directories(stap_motion SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_compile_definitions(stap_motion PRIVATE ${ODE_PRECISION})
# libompl is built without -march=native: keep this file's inline (Eigen) instantiations out of the dynamic
# symbol table so that neither library's copies interpose on the other's.
set_source_files_properties(src/transit_planner.cpp PROPERTIES COMPILE_OPTIONS -fvisibility-inlines-hidden)

include(CTest)
file(GLOB STAP_MOTION_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/test_*.cpp)
stap_add_gtests(SOURCES ${STAP_MOTION_TESTS} LIBS stap_motion TIMEOUT 300)

# Benchmarks are optional: a machine without Google Benchmark still builds and tests the library.
find_package(benchmark QUIET)
if(benchmark_FOUND)
  stap_add_benchmark(bench_kinematics SOURCES bench/bench_kinematics.cpp LIBS stap_motion)
  stap_add_benchmark(bench_collision SOURCES bench/bench_collision.cpp LIBS stap_motion)
else()
  message(STATUS "Google Benchmark not found: bench_kinematics and bench_collision are not built")
endif()

stap_install_package(DEPENDENCIES stap_core Eigen3)
