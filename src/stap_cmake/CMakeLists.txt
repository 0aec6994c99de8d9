cmake_minimum_required(VERSION 3.16)
project(stap_cmake NONE)

# Shared build conventions for every STAP package: build type, flags, library/test/bench helpers.
install(FILES
  cmake/stap_cmakeConfig.cmake
  cmake/stap_conventions.cmake
  cmake/stap_package_config.cmake.in
  cmake/stap_build_info.cmake
  cmake/stap_build_speed.cmake
  DESTINATION share/stap_cmake/cmake)
