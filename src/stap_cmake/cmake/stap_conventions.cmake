# Conventions every STAP package follows. Include through find_package(stap_cmake REQUIRED).
#
#   stap_add_library(NAME SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...] [PCH header ...])
#       Shared library NAME with include/ as its public header root, exported as <project>::NAME. PCH: headers
#       to precompile (e.g. ${STAP_PCH_CORE}, see stap_build_speed.cmake); the package's tests reuse the list.
#   stap_add_executable(NAME SOURCES ... LIBS ... [PCH header ...])
#       An installed program; PCH as for libraries (worth it for programs of several sources).
#   stap_add_gtests(SOURCES ... LIBS ... [ENVIRONMENT ...] [TIMEOUT s] [PCH header ...])
#       One gtest executable per source file, discovered into CTest; all of them share one precompiled header
#       (gtest, gmock, the library's PCH list and this PCH list).
#   stap_add_benchmark(NAME SOURCES ... LIBS ...)
#       A Google Benchmark executable, installed to lib/<project>/ (run by launch_scripts/bench.sh, not by tests).
#   stap_install_package([DEPENDENCIES pkg ...] [EXTRA_CONFIG text])
#       Installs headers, exported targets and a <project>Config.cmake that finds DEPENDENCIES.
#
# Every target made by these helpers can #include "stap_build_info.h" (STAP_BUILD_GIT_REVISION,
# STAP_BUILD_TYPE): one header per package, rewritten at build time by the <project>_build_info target (see
# stap_build_info.cmake). Include it only where the values are used (a main, one build_info.cpp): a source that
# includes it recompiles after every commit.

include_guard(GLOBAL)

option(STAP_NATIVE "Optimise for the build machine's processor (-march=native)" ON)
option(STAP_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)

# The build type when none is given: colcon.meta passes STAP_DEFAULT_BUILD_TYPE=Release, and a bare `cmake`
# build is Release too. An explicit -DCMAKE_BUILD_TYPE=Debug (e.g. `colcon build --cmake-args ...`) wins.
set(STAP_DEFAULT_BUILD_TYPE "Release" CACHE STRING "Build type used when CMAKE_BUILD_TYPE is not set")
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE ${STAP_DEFAULT_BUILD_TYPE} CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

# Installed executables find the workspace's libraries without sourcing setup.bash.
set(CMAKE_INSTALL_RPATH "${CMAKE_INSTALL_PREFIX}/lib")
set(CMAKE_INSTALL_RPATH_USE_LINK_PATH ON)

include(GNUInstallDirs)
set(CMAKE_INSTALL_LIBDIR lib)

include(${CMAKE_CURRENT_LIST_DIR}/stap_build_speed.cmake)  # ccache, precompiled headers, lld

set(_STAP_BUILD_INFO_SCRIPT ${CMAKE_CURRENT_LIST_DIR}/stap_build_info.cmake)
find_package(Git QUIET)

# The package's build-info header: one custom target per package, run on every build (it has no output that
# could be up to date), which rewrites the header only when the revision or build type changed.
function(_stap_use_build_info target)
  set(dir ${PROJECT_BINARY_DIR}/stap_build_info)
  if(NOT TARGET ${PROJECT_NAME}_build_info)
    add_custom_target(${PROJECT_NAME}_build_info
      COMMAND ${CMAKE_COMMAND} -DOUTPUT=${dir}/stap_build_info.h -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
        -DBUILD_TYPE=${CMAKE_BUILD_TYPE} -DGIT_EXECUTABLE=${GIT_EXECUTABLE} -P ${_STAP_BUILD_INFO_SCRIPT}
      BYPRODUCTS ${dir}/stap_build_info.h
      COMMENT "Build info of ${PROJECT_NAME} (git revision, build type)"
      VERBATIM)
  endif()
  target_include_directories(${target} PRIVATE ${dir})
  add_dependencies(${target} ${PROJECT_NAME}_build_info)
endfunction()

function(_stap_apply_flags target)
  _stap_use_build_info(${target})
  # -Wno-maybe-uninitialized: GCC 12 reports false positives inside Eigen's fixed-size reductions with AVX-512.
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wno-unused-parameter
                                           $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
  if(STAP_WARNINGS_AS_ERRORS)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(STAP_NATIVE AND CMAKE_BUILD_TYPE STREQUAL "Release")
    # PUBLIC on libraries: Eigen types change their alignment with the instruction set, so code that links a
    # STAP library must be compiled with the same flag or it crashes. Exported targets carry it to consumers.
    get_target_property(kind ${target} TYPE)
    if(kind STREQUAL "SHARED_LIBRARY" OR kind STREQUAL "STATIC_LIBRARY")
      target_compile_options(${target} PUBLIC -march=native)
    else()
      target_compile_options(${target} PRIVATE -march=native)
    endif()
  endif()
endfunction()

function(stap_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS;PCH" ${ARGN})
  add_library(${name} SHARED ${ARG_SOURCES})
  add_library(${PROJECT_NAME}::${name} ALIAS ${name})
  target_include_directories(${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:include>)
  target_link_libraries(${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  _stap_apply_flags(${name})
  _stap_precompile(${name} "${ARG_SOURCES}" ${ARG_PCH})
  set(_STAP_LIBRARY_PCH ${ARG_PCH} PARENT_SCOPE)  # the package's tests precompile the same headers
  install(TARGETS ${name} EXPORT ${PROJECT_NAME}Targets
    LIBRARY DESTINATION lib ARCHIVE DESTINATION lib RUNTIME DESTINATION bin
    INCLUDES DESTINATION include)
endfunction()

function(stap_add_executable name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;PCH" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  _stap_apply_flags(${name})
  _stap_precompile(${name} "${ARG_SOURCES}" ${ARG_PCH})
  install(TARGETS ${name} RUNTIME DESTINATION bin)
endfunction()

function(stap_add_gtests)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LIBS;ENVIRONMENT;PCH" ${ARGN})
  if(NOT BUILD_TESTING)
    return()
  endif()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  list(GET ARG_SOURCES 0 first_source)
  get_filename_component(first_test ${first_source} NAME_WE)
  foreach(source ${ARG_SOURCES})
    get_filename_component(test_name ${source} NAME_WE)
    add_executable(${test_name} ${source})
    target_link_libraries(${test_name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gmock GTest::gtest_main)
    _stap_apply_flags(${test_name})
    _stap_precompile_test(${test_name} ${first_test} "${ARG_SOURCES}" ${_STAP_LIBRARY_PCH} ${ARG_PCH})
    # No XML_OUTPUT_DIR: colcon test-result would count every test twice. PRE_TEST: the test list is read
    # when ctest runs, not by running every test binary at build time.
    gtest_discover_tests(${test_name}
      DISCOVERY_MODE PRE_TEST
      DISCOVERY_TIMEOUT 60
      PROPERTIES TIMEOUT ${ARG_TIMEOUT} ENVIRONMENT "${ARG_ENVIRONMENT}")
  endforeach()
endfunction()

function(stap_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  find_package(benchmark REQUIRED)
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark)
  _stap_apply_flags(${name})
  install(TARGETS ${name} RUNTIME DESTINATION lib/${PROJECT_NAME})
endfunction()

function(stap_install_package)
  cmake_parse_arguments(ARG "" "EXTRA_CONFIG" "DEPENDENCIES" ${ARGN})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/include)
    install(DIRECTORY include/ DESTINATION include)
  endif()
  set(STAP_PACKAGE_DEPENDENCIES ${ARG_DEPENDENCIES})
  set(STAP_PACKAGE_EXTRA_CONFIG "${ARG_EXTRA_CONFIG}")
  configure_file(${stap_cmake_DIR}/stap_package_config.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/${PROJECT_NAME}Config.cmake @ONLY)
  install(EXPORT ${PROJECT_NAME}Targets NAMESPACE ${PROJECT_NAME}:: DESTINATION share/${PROJECT_NAME}/cmake)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/${PROJECT_NAME}Config.cmake DESTINATION share/${PROJECT_NAME}/cmake)
endfunction()
