cmake_minimum_required(VERSION 3.16)
project(stap_core VERSION 0.1.0 LANGUAGES CXX)

find_package(stap_cmake REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)

# Sources and tests are picked up by pattern so that each header/source/test trio can be added on its own.
file(GLOB STAP_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
stap_add_library(stap_core
  SOURCES ${STAP_CORE_SOURCES}
  PUBLIC_DEPS Eigen3::Eigen yaml-cpp
  PCH ${STAP_PCH_CORE})
target_link_libraries(stap_core PRIVATE ${CMAKE_DL_LIBS})  # dladdr: where an installed library lives

include(CTest)
file(GLOB STAP_CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/test_*.cpp)
stap_add_gtests(SOURCES ${STAP_CORE_TESTS} LIBS stap_core)

stap_install_package(DEPENDENCIES Eigen3 yaml-cpp)
