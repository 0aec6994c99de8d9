cmake_minimum_required(VERSION 3.16)
project(perception_server VERSION 0.1.0 LANGUAGES CXX)

# perception_server: the cell camera's perception as a component (stap_container type
# perception_server::PerceptionServer, or perception_server_main standalone): frames from an image directory,
# a video (OpenCV VideoCapture) or rt/stap/camera/image, through stap_perception, to the latched
# rt/stap/<name>/world_state and the <name>/perceive service.

find_package(stap_cmake REQUIRED)
find_package(stap_dds REQUIRED)
find_package(stap_perception REQUIRED)
find_package(sim_server REQUIRED)
find_package(stap_sim REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio)

stap_add_library(perception_server_components
  SOURCES src/conversions.cpp src/image_source.cpp src/perception_service.cpp src/perception_server.cpp
          src/perceived_task.cpp
  PUBLIC_DEPS stap_dds::stap_dds stap_perception::stap_perception sim_server::sim_server_components opencv_core
  PRIVATE_DEPS stap_perception::stap_perception_synthetic opencv_imgproc opencv_imgcodecs opencv_videoio
  PCH ${STAP_PCH_DDS})
target_compile_definitions(perception_server_components PRIVATE
  PERCEPTION_SOURCE_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../config/perception")
stap_add_executable(perception_server_main SOURCES src/perception_server_main.cpp
  LIBS -Wl,--no-as-needed perception_server_components -Wl,--as-needed)

include(CTest)
stap_add_gtests(SOURCES test/test_conversions.cpp test/test_image_source.cpp test/test_perception_service.cpp
                        test/test_perception_server.cpp test/test_perceived_task.cpp
                LIBS perception_server_components stap_perception::stap_perception_synthetic stap_sim::stap_sim
                     opencv_imgproc opencv_imgcodecs opencv_videoio
                TIMEOUT 120
                ENVIRONMENT "STAP_PERCEPTION_CONFIG_DIR=${CMAKE_CURRENT_SOURCE_DIR}/../../config/perception")

stap_install_package(DEPENDENCIES stap_dds stap_perception sim_server OpenCV)
