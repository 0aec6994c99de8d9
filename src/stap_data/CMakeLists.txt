cmake_minimum_required(VERSION 3.16)
project(stap_data VERSION 0.1.0 LANGUAGES CXX)

# Labelled-execution datasets (issue "The dataset pipeline"): symbolic states and their valid calls, the
# dataset action sampler, shard generation by execution in the simulator. Joins stap_sim with stap_nn's shard
# format; the training from shards lives in stap_nn, which stays simulator-free.

find_package(stap_cmake REQUIRED)
find_package(stap_core REQUIRED)
find_package(stap_sim REQUIRED)
find_package(stap_nn REQUIRED)

file(GLOB STAP_DATA_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
stap_add_library(stap_data
  SOURCES ${STAP_DATA_SOURCES}
  PUBLIC_DEPS stap_sim::stap_sim stap_nn::stap_nn stap_core::stap_core
  PCH ${STAP_PCH_CORE} <Eigen/Dense> <nlohmann/json.hpp>)

include(CTest)
file(GLOB STAP_DATA_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/test_*.cpp)
stap_add_gtests(SOURCES ${STAP_DATA_TESTS} LIBS stap_data TIMEOUT 240)
if(BUILD_TESTING)
  # The generator test proposes actions with the shipped dataset actor.
  target_compile_definitions(test_generator PRIVATE STAP_SOURCE_MODELS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../models")
endif()

stap_install_package(DEPENDENCIES stap_core stap_sim stap_nn)
