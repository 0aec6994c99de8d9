cmake_minimum_required(VERSION 3.16)
project(stap_motion VERSION 0.1.0 LANGUAGES CXX)

find_package(stap_cmake REQUIRED)
find_package(stap_core REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)

file(GLOB STAP_MOTION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
stap_add_library(stap_motion
  SOURCES ${STAP_MOTION_SOURCES}
  PUBLIC_DEPS stap_core::stap_core Eigen3::Eigen)

include(CTest)
file(GLOB STAP_MOTION_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/test_*.cpp)
stap_add_gtests(SOURCES ${STAP_MOTION_TESTS} LIBS stap_motion)

# Benchmarks are optional: a machine without Google Benchmark still builds and tests the library.
find_package(benchmark QUIET)
if(benchmark_FOUND)
  stap_add_benchmark(bench_kinematics SOURCES bench/bench_kinematics.cpp LIBS stap_motion)
else()
  message(STATUS "Google Benchmark not found: bench_kinematics is not built")
endif()

stap_install_package(DEPENDENCIES stap_core Eigen3)
