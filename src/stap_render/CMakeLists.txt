cmake_minimum_required(VERSION 3.16)
project(stap_render VERSION 0.1.0 LANGUAGES CXX)

find_package(stap_cmake REQUIRED)
find_package(stap_core REQUIRED)
find_package(stap_motion REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(stap_cli REQUIRED)

# cv::Mat and cv::Point appear in the public headers, so opencv_core is public; drawing and PNG encoding are not.
file(GLOB STAP_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
stap_add_library(stap_render
  SOURCES ${STAP_RENDER_SOURCES}
  PUBLIC_DEPS stap_core::stap_core Eigen3::Eigen opencv_core
  PRIVATE_DEPS stap_motion::stap_motion opencv_imgproc opencv_imgcodecs
  PCH ${STAP_PCH_CORE} <opencv2/core.hpp> <opencv2/imgproc.hpp>)

# `stap_render_demo OUTDIR`: a hand-built Hook Reach scene and a fake 4-step sequence, written as PNGs.
stap_add_executable(stap_render_demo
  SOURCES demo/stap_render_demo.cpp
  LIBS stap_render stap_motion::stap_motion stap_cli::stap_cli)

include(CTest)
file(GLOB STAP_RENDER_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/test_*.cpp)
stap_add_gtests(SOURCES ${STAP_RENDER_TESTS} LIBS stap_render opencv_imgcodecs opencv_imgproc)

stap_install_package(DEPENDENCIES stap_core Eigen3 OpenCV)
