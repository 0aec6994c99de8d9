cmake_minimum_required(VERSION 3.16)
project(stap_sim VERSION 0.1.0 LANGUAGES CXX)

find_package(stap_cmake REQUIRED)
find_package(stap_core REQUIRED)
find_package(stap_motion REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(stap_cli REQUIRED)  # the command lines of bench_transit and stap_sim_heuristic_rates
# Debian's libode-dev ships pkg-config only (debian_stack.md §4). ODE stays a PRIVATE dependency: no public
# header includes it, so the planner and the components never see ODE.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
pkg_get_variable(ODE_PRECISION ode precision)

file(GLOB STAP_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
stap_add_library(stap_sim
  SOURCES ${STAP_SIM_SOURCES}
  PUBLIC_DEPS stap_core::stap_core stap_motion::stap_motion Eigen3::Eigen
  PRIVATE_DEPS PkgConfig::ODE
  PCH ${STAP_PCH_CORE})
target_compile_definitions(stap_sim PRIVATE ${ODE_PRECISION})

include(CTest)
file(GLOB STAP_SIM_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/test_*.cpp)
# White-box physics tests drive the internal World (src/world.hpp), so they see ODE too.
stap_add_gtests(SOURCES ${STAP_SIM_TESTS} LIBS stap_sim PkgConfig::ODE TIMEOUT 300)
if(BUILD_TESTING)
  foreach(test_source ${STAP_SIM_TESTS})
    get_filename_component(test_name ${test_source} NAME_WE)
    target_include_directories(${test_name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
    target_compile_definitions(${test_name} PRIVATE ${ODE_PRECISION})
  endforeach()
endif()

stap_add_benchmark(bench_primitives SOURCES bench/bench_primitives.cpp LIBS stap_sim)
stap_add_benchmark(bench_transit SOURCES bench/bench_transit.cpp LIBS stap_sim stap_cli::stap_cli)
stap_add_executable(stap_sim_heuristic_rates SOURCES bench/heuristic_success_rates.cpp LIBS stap_sim stap_cli::stap_cli)

# Task specifications (format: config/tasks/README.md), found at run time by stap::sim::load_task.
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/../../config/tasks/ DESTINATION share/${PROJECT_NAME}/tasks
        FILES_MATCHING PATTERN "*.yaml" PATTERN "README.md")
target_compile_definitions(stap_sim PRIVATE STAP_SIM_SOURCE_TASKS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../config/tasks")

stap_install_package(DEPENDENCIES stap_core stap_motion Eigen3)
