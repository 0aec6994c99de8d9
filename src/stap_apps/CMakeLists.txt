cmake_minimum_required(VERSION 3.16)
project(stap_apps VERSION 0.1.0 LANGUAGES CXX)

# Command-line programs. Each program is a main.cpp that dispatches to one source file per subcommand
# (src/<program>_<subcommand>.cpp), declared in src/<program>_commands.hpp.

find_package(stap_cmake REQUIRED)
find_package(stap_core REQUIRED)
find_package(stap_sim REQUIRED)
find_package(stap_render REQUIRED)
find_package(stap_nn REQUIRED)
find_package(stap_planning REQUIRED)
find_package(stap_data REQUIRED)
find_package(stap_cli REQUIRED)
find_package(stap_symbolic REQUIRED)
find_package(task_planner_server REQUIRED)  # its DDS-free task_planner_server_pddl only (the TAMP evaluation)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)

# stap_sim: `stap_sim sample ...` (scene generation), `stap_sim run ...` (execute and render a task).
stap_add_executable(stap_sim
  SOURCES src/stap_sim_main.cpp src/stap_sim_sample.cpp src/stap_sim_run.cpp
  LIBS stap_cli::stap_cli stap_sim::stap_sim stap_render::stap_render stap_core::stap_core
  PCH ${STAP_PCH_CORE})

# stap_train: `stap_train skill NAME ...` (SAC for one skill, resumable; installs models/<skill>/).
stap_add_executable(stap_train
  SOURCES src/stap_train_main.cpp src/stap_train_skill.cpp src/stap_train_dynamics.cpp src/stap_train_uncertainty.cpp
    src/stap_train_critic.cpp src/stap_train_actor.cpp
    src/progress_bar.cpp src/learning_curves.cpp
  LIBS stap_cli::stap_cli stap_nn::stap_nn stap_sim::stap_sim stap_core::stap_core opencv_imgproc opencv_imgcodecs
  PCH ${STAP_PCH_CORE} <Eigen/Dense> <nlohmann/json.hpp>)

# stap_eval: `stap_eval run ...` (planners on tasks, resumable, parallel shards), `stap_eval shard|merge` (batch
# engines), `stap_eval report DIR`, `stap_eval tamp` (the TAMP evaluation).
stap_add_executable(stap_eval
  SOURCES src/stap_eval_main.cpp src/stap_eval_run.cpp src/stap_eval_report.cpp src/evaluation.cpp src/process_pool.cpp
    src/evaluation_charts.cpp src/progress_bar.cpp src/stap_eval_options.cpp src/stap_eval_shards.cpp
    src/stap_eval_shard_runner.cpp src/stap_eval_shard.cpp src/stap_eval_merge.cpp
    src/stap_eval_tamp.cpp src/tamp_evaluation.cpp src/tamp_report.cpp src/method_libraries.cpp
  LIBS task_planner_server::task_planner_server_pddl stap_symbolic::stap_symbolic stap_cli::stap_cli stap_planning::stap_planning stap_sim::stap_sim stap_nn::stap_nn stap_core::stap_core opencv_imgcodecs
    opencv_imgproc
  PCH ${STAP_PCH_CORE} <Eigen/Dense> <nlohmann/json.hpp>)

# stap_data: `stap_data generate PRIMITIVE` (labelled-execution shards over worker processes, resumable),
# `stap_data summary PRIMITIVE` (per call type: executions, success rate, failure reasons), `stap_data evaluate
# PRIMITIVE` (libraries on held-out episodes: success overall and on the feasible subset, critic calibration).
stap_add_executable(stap_data
  SOURCES src/stap_data_main.cpp src/stap_data_generate.cpp src/stap_data_evaluate.cpp src/process_pool.cpp src/progress_bar.cpp
  LIBS stap_data::stap_data stap_nn::stap_nn stap_cli::stap_cli)

# The planning time of the first full plan with the shipped library (launch_scripts/bench.sh planning).
stap_add_benchmark(bench_planning SOURCES bench/bench_planning.cpp
  LIBS stap_planning::stap_planning stap_sim::stap_sim stap_nn::stap_nn)

include(CTest)
if(BUILD_TESTING)
  # Smoke tests of the CLI: a short seed range succeeds; a bad task name and bad usage fail.
  add_test(NAME stap_sim_sample_smoke COMMAND stap_sim sample --task hook_reach_1 --seeds 0:3)
  add_test(NAME stap_sim_sample_unknown_task COMMAND stap_sim sample --task no_such_task --seeds 0:1)
  set_tests_properties(stap_sim_sample_unknown_task PROPERTIES WILL_FAIL TRUE)
  add_test(NAME stap_sim_bad_usage COMMAND stap_sim sample --seeds 5:2 --task hook_reach_1)
  set_tests_properties(stap_sim_bad_usage PROPERTIES WILL_FAIL TRUE)
  set_tests_properties(stap_sim_sample_smoke PROPERTIES TIMEOUT 120)
  add_test(NAME stap_sim_sample_unsatisfiable
    COMMAND stap_sim sample --task ${CMAKE_CURRENT_SOURCE_DIR}/test/unsatisfiable.yaml --seeds 0:2 --max-attempts 5)
  set_tests_properties(stap_sim_sample_unsatisfiable PROPERTIES
    PASS_REGULAR_EXPRESSION "FAILED: task 'unsatisfiable', seed 0: .*free\\(blue_box\\) in 5 attempts.*1 of 1 tasks had failing seeds")
  # Hook Reach 1 with heuristic actions renders the initial scene, one PNG per step and the overview.
  add_test(NAME stap_sim_run_renders_hook_reach
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test/run_renders.sh $<TARGET_FILE:stap_sim> ${CMAKE_CURRENT_BINARY_DIR}/run_out)
  set_tests_properties(stap_sim_run_renders_hook_reach PROPERTIES TIMEOUT 120)
  # stap_train on a tiny configuration: trains, tests, installs; a second run resumes; bad usage fails.
  add_test(NAME stap_train_skill_tiny
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test/train_tiny.sh $<TARGET_FILE:stap_train> ${CMAKE_CURRENT_BINARY_DIR}/train_out)
  set_tests_properties(stap_train_skill_tiny PROPERTIES TIMEOUT 240)
  # stap_eval on two instances: rows, report, resume, bad usage.
  add_test(NAME stap_eval_smoke
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test/eval_smoke.sh $<TARGET_FILE:stap_eval> ${CMAKE_CURRENT_BINARY_DIR}/eval_out
      ${CMAKE_CURRENT_SOURCE_DIR}/../../models)
  set_tests_properties(stap_eval_smoke PROPERTIES TIMEOUT 300)
  # The TAMP evaluation on one instance: the row, the report, resume, a second shard, bad usage.
  add_test(NAME stap_eval_tamp
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test/eval_tamp.sh $<TARGET_FILE:stap_eval> ${CMAKE_CURRENT_BINARY_DIR}/eval_tamp_out
      ${CMAKE_CURRENT_SOURCE_DIR}/../../models)
  set_tests_properties(stap_eval_tamp PROPERTIES TIMEOUT 180)
  # Evaluation shards: 2 shards + merge equal stap_eval run; idempotent, concurrent-safe; bad shards named.
  add_test(NAME stap_eval_shards
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test/eval_shards.sh $<TARGET_FILE:stap_eval> ${CMAKE_CURRENT_BINARY_DIR}/eval_shards_out
      ${CMAKE_CURRENT_SOURCE_DIR}/../../models)
  set_tests_properties(stap_eval_shards PROPERTIES TIMEOUT 180)
  # The scale-out engines over the same shards: GNU parallel (launch_scripts/parallel_eval.sh) and a single-node
  # SLURM cluster on 127.0.0.1 started by the test (launch_scripts/slurm/), each compared with stap_eval run.
  add_test(NAME stap_eval_parallel
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test/eval_parallel.sh $<TARGET_FILE:stap_eval> ${CMAKE_CURRENT_BINARY_DIR}/eval_parallel_out
      ${CMAKE_CURRENT_SOURCE_DIR}/../../models ${CMAKE_CURRENT_SOURCE_DIR}/../..)
  add_test(NAME stap_eval_slurm
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test/slurm_eval_array.sh $<TARGET_FILE:stap_eval> ${CMAKE_CURRENT_BINARY_DIR}/eval_slurm_out
      ${CMAKE_CURRENT_SOURCE_DIR}/../../models ${CMAKE_CURRENT_SOURCE_DIR}/../..)
  set_tests_properties(stap_eval_parallel stap_eval_slurm PROPERTIES TIMEOUT 300)
  # The dataset pipeline on a tiny configuration: generate, determinism, resume, bad input named, train, install.
  add_test(NAME stap_data_pipeline_tiny
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test/dataset_pipeline_tiny.sh $<TARGET_FILE:stap_data> $<TARGET_FILE:stap_train>
      ${CMAKE_CURRENT_BINARY_DIR}/dataset_out)
  set_tests_properties(stap_data_pipeline_tiny PROPERTIES TIMEOUT 300)
  add_test(NAME stap_train_bad_usage COMMAND stap_train skill pick --steps many)
  set_tests_properties(stap_train_bad_usage PROPERTIES WILL_FAIL TRUE)
endif()
