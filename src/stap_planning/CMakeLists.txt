cmake_minimum_required(VERSION 3.16)
project(stap_planning VERSION 0.1.0 LANGUAGES CXX)

# STAP planning: the objective, shooting, CEM (random/policy), greedy, the oracle, SCOD filtering and the
# lower confidence bound, closed-loop execution. Depends on stap_nn and stap_core's TaskSimulator interface
# only (no simulator, no DDS).

find_package(stap_cmake REQUIRED)
find_package(stap_core REQUIRED)
find_package(stap_nn REQUIRED)

file(GLOB STAP_PLANNING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
stap_add_library(stap_planning
  SOURCES ${STAP_PLANNING_SOURCES}
  PUBLIC_DEPS stap_nn::stap_nn stap_core::stap_core
  PCH ${STAP_PCH_CORE} <Eigen/Dense> <nlohmann/json.hpp>)
target_link_libraries(stap_planning PRIVATE ${CMAKE_DL_LIBS})
target_compile_definitions(stap_planning PRIVATE
  STAP_PLANNING_SOURCE_PLANNERS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../config/planners")

# Planner presets (config/planners/*.yaml), found at run time by load_planner_preset.
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/../../config/planners/ DESTINATION share/${PROJECT_NAME}/planners
  FILES_MATCHING PATTERN "*.yaml")

include(CTest)
file(GLOB STAP_PLANNING_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/test_*.cpp)
stap_add_gtests(SOURCES ${STAP_PLANNING_TESTS} LIBS stap_planning TIMEOUT 120)

stap_install_package(DEPENDENCIES stap_core stap_nn)
if(BUILD_TESTING)
  # The shipped library, for the tests that plan with the real models.
  target_compile_definitions(test_library_skill_models PRIVATE
    STAP_PLANNING_MODELS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../models")
endif()
