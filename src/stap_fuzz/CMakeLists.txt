cmake_minimum_required(VERSION 3.16)
project(stap_fuzz VERSION 0.1.0 LANGUAGES CXX)

# Fuzz targets (LLVMFuzzerTestOneInput) for the decoders and validators of outside bytes. Built two ways:
#   - normally (any compiler): each target linked with src/replay_main.cpp, a ctest test per target replays
#     the committed corpora (corpus/<target>/ seeds, regressions/<target>/ inputs that once crashed);
#   - STAP_FUZZ_SANITIZE=ON (clang, launch_scripts/fuzz.sh): linked with libFuzzer under ASan and UBSan.

find_package(stap_cmake REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(stap_interfaces REQUIRED)
find_package(stap_core REQUIRED)
find_package(stap_dds REQUIRED)
find_package(stap_nn REQUIRED)
find_package(stap_sim REQUIRED)
find_package(stap_symbolic REQUIRED)
find_package(stap_planning REQUIRED)
find_package(sim_server REQUIRED)
find_package(skill_server REQUIRED)
find_package(planner_server REQUIRED)
find_package(motion_server REQUIRED)
find_package(executive REQUIRED)
find_package(task_planner_server REQUIRED)
find_package(stap_perception REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgcodecs)

option(STAP_FUZZ_SANITIZE "Build libFuzzer binaries with ASan and UBSan (clang) instead of the replay tests" OFF)
set(SANITIZERS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)

# target name → libraries
set(TARGETS
  cdr_requests "stap_interfaces::stap_interfaces"
  yaml_codec "stap_interfaces::stap_interfaces"
  parameter_files "stap_dds::stap_dds|sim_server::sim_server_components|skill_server::skill_server_components|planner_server::planner_server_components|motion_server::motion_server_components|executive::executive_components|task_planner_server::task_planner_server_components"
  task_yaml "stap_sim::stap_sim|task_planner_server::task_planner_server_pddl"
  planner_presets "stap_planning::stap_planning"
  safetensors "stap_nn::stap_nn"
  replay_buffer "stap_nn::stap_nn"
  model_files "stap_nn::stap_nn|nlohmann_json::nlohmann_json"
  dataset_shards "stap_nn::stap_nn|nlohmann_json::nlohmann_json"
  pddl "stap_symbolic::stap_symbolic"
  sim_requests "sim_server::sim_server_components"
  skill_requests "skill_server::skill_server_components"
  planner_requests "planner_server::planner_server_components"
  motion_requests "motion_server::motion_server_components"
  executive_requests "planner_server::planner_server_components|sim_server::sim_server_components|task_planner_server::task_planner_server_pddl"
  component_requests "motion_server::motion_server_components|stap_dds::stap_dds"
  images "stap_perception::stap_perception|opencv_imgcodecs"
  perception_files "stap_perception::stap_perception")

add_library(stap_fuzz_support STATIC src/fuzz_support.cpp src/temp_file.cpp)
target_include_directories(stap_fuzz_support PUBLIC src)
target_link_libraries(stap_fuzz_support PUBLIC fastrtps stap_dds::stap_dds)
if(STAP_FUZZ_SANITIZE)
  target_compile_options(stap_fuzz_support PRIVATE -fsanitize=fuzzer-no-link,address,undefined -g)
endif()

# The replay driver (main over corpus directories), compiled once and linked into every replay binary.
if(NOT STAP_FUZZ_SANITIZE)
  add_library(stap_fuzz_replay_main OBJECT src/replay_main.cpp)
  target_link_libraries(stap_fuzz_replay_main PRIVATE stap_fuzz_support)
  _stap_apply_flags(stap_fuzz_replay_main)
endif()

include(CTest)
list(LENGTH TARGETS n)
math(EXPR last "${n} - 1")
foreach(i RANGE 0 ${last} 2)
  math(EXPR j "${i} + 1")
  list(GET TARGETS ${i} name)
  list(GET TARGETS ${j} libs)
  string(REPLACE "|" ";" libs "${libs}")
  if(STAP_FUZZ_SANITIZE)
    add_executable(fuzz_${name} targets/${name}.cpp)
    target_compile_options(fuzz_${name} PRIVATE ${SANITIZERS})
    target_link_options(fuzz_${name} PRIVATE ${SANITIZERS})
  else()
    add_executable(fuzz_${name} targets/${name}.cpp $<TARGET_OBJECTS:stap_fuzz_replay_main>)
  endif()
  target_link_libraries(fuzz_${name} PRIVATE stap_fuzz_support ${libs})
  target_compile_definitions(fuzz_${name} PRIVATE STAP_FUZZ_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../..")
  _stap_apply_flags(fuzz_${name})
  if(NOT STAP_FUZZ_SANITIZE AND BUILD_TESTING)
    add_test(NAME fuzz_replay_${name}
      COMMAND fuzz_${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    set_tests_properties(fuzz_replay_${name} PROPERTIES TIMEOUT 60 LABELS fuzz_replay)
  endif()
endforeach()

if(NOT STAP_FUZZ_SANITIZE)
  # Writes the seed corpora (run by hand; its output is committed under corpus/).
  add_executable(stap_fuzz_make_seeds src/make_seeds.cpp)
  target_link_libraries(stap_fuzz_make_seeds PRIVATE stap_fuzz_support executive::executive_components
    motion_server::motion_server_components skill_server::skill_server_components
    planner_server::planner_server_components task_planner_server::task_planner_server_components stap_nn::stap_nn
    stap_perception::stap_perception_synthetic opencv_imgcodecs)
  target_compile_definitions(stap_fuzz_make_seeds PRIVATE STAP_FUZZ_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../..")
  _stap_apply_flags(stap_fuzz_make_seeds)
endif()

install(FILES package.xml DESTINATION share/${PROJECT_NAME})
