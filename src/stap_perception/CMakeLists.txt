cmake_minimum_required(VERSION 3.16)
project(stap_perception VERSION 0.1.0 LANGUAGES CXX)

# stap_perception: the camera model, AprilTags (Debian's libapriltag), colour segmentation and box fitting, the
# perception pipeline (no DDS); stap_perception_synthetic: the synthetic camera that renders simulator snapshots
# with a noise model, for tests, benchmarks and the accuracy figures.

find_package(stap_cmake REQUIRED)
find_package(stap_core REQUIRED)
find_package(stap_motion REQUIRED)
find_package(stap_sim REQUIRED)
find_package(stap_cli REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d)
find_package(apriltag REQUIRED)

# Small translation units: OpenCV headers are slow to parse on this machine.
stap_add_library(stap_perception
  SOURCES src/camera_model.cpp src/camera_yaml.cpp src/perception_config.cpp src/tag_detector.cpp
          src/tag_layout.cpp src/tag_pose.cpp src/object_tags.cpp src/color_segmentation.cpp src/box_fit.cpp
          src/perception.cpp src/perception_boxes.cpp src/overlay.cpp src/color_calibration.cpp
          src/camera_refinement.cpp
  PUBLIC_DEPS stap_core::stap_core Eigen3::Eigen opencv_core
  PRIVATE_DEPS apriltag::apriltag opencv_imgproc opencv_calib3d yaml-cpp)

stap_add_library(stap_perception_synthetic
  SOURCES src/synthetic_camera.cpp src/synthetic_noise.cpp
  PUBLIC_DEPS stap_perception stap_core::stap_core opencv_core
  PRIVATE_DEPS stap_motion::stap_motion stap_sim::stap_sim opencv_imgproc opencv_imgcodecs opencv_calib3d)

# `stap_perception calibrate|perceive|render|evaluate`: thresholds from a labelled image, one image through the
# pipeline, synthetic camera views, and the accuracy figures on generated scenes.
stap_add_executable(stap_perception_tool
  SOURCES tools/stap_perception_main.cpp tools/evaluate.cpp
  LIBS stap_perception stap_perception_synthetic stap_sim::stap_sim stap_cli::stap_cli opencv_imgcodecs opencv_imgproc)
set_target_properties(stap_perception_tool PROPERTIES OUTPUT_NAME stap_perception)
target_compile_definitions(stap_perception_tool PRIVATE
  STAP_PERCEPTION_INSTALLED_CONFIG="${CMAKE_INSTALL_PREFIX}/share/stap_perception/config")

install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/../../config/perception/ DESTINATION share/stap_perception/config)

include(CTest)
file(GLOB STAP_PERCEPTION_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/test_*.cpp)
stap_add_gtests(SOURCES ${STAP_PERCEPTION_TESTS}
  LIBS stap_perception stap_perception_synthetic stap_sim::stap_sim opencv_imgproc opencv_calib3d opencv_imgcodecs
  ENVIRONMENT "STAP_PERCEPTION_CONFIG_DIR=${CMAKE_CURRENT_SOURCE_DIR}/../../config/perception")

stap_add_benchmark(bench_perception SOURCES bench/bench_perception.cpp
  LIBS stap_perception stap_perception_synthetic stap_sim::stap_sim)
target_compile_definitions(bench_perception PRIVATE
  STAP_PERCEPTION_INSTALLED_CONFIG="${CMAKE_INSTALL_PREFIX}/share/stap_perception/config")

stap_install_package(DEPENDENCIES stap_core Eigen3 OpenCV)
