cmake_minimum_required(VERSION 3.16)
project(task_planner_server VERSION 0.1.0 LANGUAGES CXX)

# task_planner_server: PDDL task planning as a component (stap_container type
# task_planner_server::TaskPlannerServer, or task_planner_server_main standalone): the skeletons that reach a
# goal, over config/pddl's domains and problems or a goal over a scene. It installs config/pddl.

find_package(stap_cmake REQUIRED)
find_package(stap_dds REQUIRED)
find_package(stap_symbolic REQUIRED)
find_package(stap_sim REQUIRED)
find_package(sim_server REQUIRED)

# The DDS-free part (config/pddl's files by name, a scene as a PDDL problem): stap_eval's TAMP evaluation
# links it without the graph.
stap_add_library(task_planner_server_pddl
  SOURCES src/pddl_files.cpp src/scene_problem.cpp
  PUBLIC_DEPS stap_symbolic::stap_symbolic stap_sim::stap_sim)
target_compile_definitions(task_planner_server_pddl PRIVATE
  TASK_PLANNER_SOURCE_PDDL_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../config/pddl")
stap_add_library(task_planner_server_components
  SOURCES src/enumeration_service.cpp src/task_planner_server.cpp
  PUBLIC_DEPS task_planner_server_pddl stap_dds::stap_dds stap_symbolic::stap_symbolic stap_sim::stap_sim
    sim_server::sim_server_components
  PCH ${STAP_PCH_DDS})
stap_add_executable(task_planner_server_main SOURCES src/task_planner_server_main.cpp
  LIBS -Wl,--no-as-needed task_planner_server_components -Wl,--as-needed)

# Domains, problems and TAMP problems, found at run time by resolve_pddl_dir().
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/../../config/pddl/ DESTINATION share/${PROJECT_NAME}/pddl
        FILES_MATCHING PATTERN "*.pddl" PATTERN "*.yaml" PATTERN "*.md")

include(CTest)
stap_add_gtests(SOURCES test/test_pddl_files.cpp test/test_scene_problem.cpp test/test_enumeration_service.cpp
                        test/test_task_planner_server.cpp
                LIBS task_planner_server_components TIMEOUT 120)
# The template domains against the dataset pipeline's valid calls (stap_data, a test dependency only).
find_package(stap_data QUIET)
if(BUILD_TESTING AND stap_data_FOUND)
  stap_add_gtests(SOURCES test/test_template_domains.cpp LIBS task_planner_server_components stap_data::stap_data
                  TIMEOUT 60)
endif()

stap_install_package(DEPENDENCIES stap_dds stap_symbolic stap_sim sim_server)
