cmake_minimum_required(VERSION 3.16)
project(skill_server VERSION 0.1.0 LANGUAGES CXX)

# skill_server: batched inference of the learned skills (stap_container type skill_server::SkillServer, or
# skill_server_main standalone).

find_package(stap_cmake REQUIRED)
find_package(stap_dds REQUIRED)
find_package(stap_nn REQUIRED)

stap_add_library(skill_server_components
  SOURCES src/conversions.cpp src/skill_service.cpp src/skill_server.cpp
  PUBLIC_DEPS stap_dds::stap_dds stap_nn::stap_nn
  PCH ${STAP_PCH_DDS} <Eigen/Dense> <nlohmann/json.hpp>)
# The registration lives in static initialisers; keep the library linked into the main.
stap_add_executable(skill_server_main SOURCES src/skill_server_main.cpp
  LIBS -Wl,--no-as-needed skill_server_components -Wl,--as-needed)

include(CTest)
stap_add_gtests(SOURCES test/test_skill_service.cpp test/test_skill_server.cpp LIBS skill_server_components
  TIMEOUT 120)
if(BUILD_TESTING)
  target_include_directories(test_skill_service PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/test)
  target_include_directories(test_skill_server PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/test)
endif()

stap_install_package(DEPENDENCIES stap_dds stap_nn)
