cmake_minimum_required(VERSION 3.16)
project(stap_nn VERSION 0.1.0 LANGUAGES CXX)

# Learning: MLPs, Adam, model files, replay buffers, SAC. Depends on stap_core only (no simulator: it trains
# against stap_core's SkillEnvironment interface).

find_package(stap_cmake REQUIRED)
find_package(stap_core REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)

file(GLOB STAP_NN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
stap_add_library(stap_nn
  SOURCES ${STAP_NN_SOURCES}
  PUBLIC_DEPS stap_core::stap_core Eigen3::Eigen Threads::Threads nlohmann_json::nlohmann_json
  PCH ${STAP_PCH_CORE} <Eigen/Dense> <nlohmann/json.hpp>)
# Model manifests record the git revision of the build: src/build_info.cpp includes stap_cmake's
# "stap_build_info.h", rewritten at build time on every build.

include(CTest)
file(GLOB STAP_NN_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/test_*.cpp)
stap_add_gtests(SOURCES ${STAP_NN_TESTS} LIBS stap_nn TIMEOUT 120)
if(BUILD_TESTING)
  foreach(test_source ${STAP_NN_TESTS})
    get_filename_component(test_name ${test_source} NAME_WE)
    # White-box tests may include the internal headers in src/.
    target_include_directories(${test_name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  endforeach()
  # The shipped library in the source tree, read at test time.
  target_compile_definitions(test_committed_models PRIVATE
    STAP_SOURCE_MODELS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../models")
endif()

stap_add_benchmark(bench_mlp SOURCES bench/bench_mlp.cpp LIBS stap_nn)
find_package(stap_cli REQUIRED)  # bench_rollout's command line
stap_add_benchmark(bench_rollout SOURCES bench/bench_rollout.cpp LIBS stap_nn stap_cli::stap_cli)
target_include_directories(bench_rollout PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/test)  # the tests' random skills

stap_install_package(DEPENDENCIES stap_core Eigen3 Threads nlohmann_json)
