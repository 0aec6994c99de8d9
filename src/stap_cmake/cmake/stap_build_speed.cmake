# Build speed, included by stap_conventions.cmake (measured figures: README, "Building by hand").
#
#   STAP_CCACHE (ON)   compile through ccache when it is installed, so that a rebuild from nothing (rm -rf build
#                      install) of unchanged sources takes the cache's answers.
#   STAP_PCH (OFF)     precompiled headers: stap_add_library(... PCH <header>...) for a library's heavy
#                      third-party headers, and one shared precompiled header per package for its tests
#                      (gtest, gmock and the PCH list given to stap_add_gtests). Off by default. With GCC a
#                      whole clean build took more CPU (its .gch files are 120-190 MB and every TU loads one);
#                      with clang (CC=clang CXX=clang++) a build from nothing took 9 min 19 s instead of GCC's
#                      15 min 18 s, but a clang PCH names its own absolute path, so ccache entries cannot be
#                      shared between clones at different paths (CI's clean clone would rebuild everything).
#   STAP_LLD (ON)      link with lld when it is installed (several times faster than ld.bfd on the tests).

include_guard(GLOBAL)

option(STAP_CCACHE "Compile through ccache when it is installed" ON)
option(STAP_PCH "Precompile heavy third-party headers (one PCH per library, one shared by a package's tests)" OFF)
option(STAP_LLD "Link with lld when it is installed" ON)

if(STAP_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(STAP_CCACHE_PROGRAM ccache)
  if(STAP_CCACHE_PROGRAM)
    # Sources compiled with a precompiled header are cacheable only with this sloppiness (ccache manual,
    # "Precompiled headers"); the .gch is new after every clean build, hence the mtime/ctime entries.
    # CCACHE_BASEDIR makes the paths inside the workspace relative (colcon builds every package in
    # <workspace>/build/<package>), so a clone at another path, as CI's clean clone, hits the same entries.
    # Not with precompiled headers: a clang PCH names the absolute path of the header it was built from, so one
    # restored from a clone at another path fails every TU that misses ("could not find file ... referenced by
    # AST file"); without the base directory, entries of another path simply miss.
    get_filename_component(_stap_workspace "${CMAKE_BINARY_DIR}/../.." ABSOLUTE)
    set(_stap_ccache_basedir CCACHE_BASEDIR=${_stap_workspace})
    if(STAP_PCH)
      set(_stap_ccache_basedir)
    endif()
    set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env
        CCACHE_SLOPPINESS=pch_defines,time_macros,include_file_mtime,include_file_ctime
        ${_stap_ccache_basedir} ${STAP_CCACHE_PROGRAM})
  endif()
endif()

if(STAP_LLD)
  find_program(STAP_LLD_PROGRAM ld.lld)
  if(STAP_LLD_PROGRAM)
    add_link_options(-fuse-ld=lld)
  endif()
endif()

# Header lists for stap_add_library(... PCH ...): what nearly every TU of a package parses through its includes.
set(STAP_PCH_STD <algorithm> <array> <chrono> <cmath> <cstdint> <functional> <map> <memory> <mutex> <optional>
    <set> <sstream> <stdexcept> <string> <thread> <utility> <vector>)
# stap_core's public headers: Eigen and yaml-cpp (config.hpp) reach every package that uses stap_core.
set(STAP_PCH_CORE ${STAP_PCH_STD} <Eigen/Core> <Eigen/Geometry> <yaml-cpp/yaml.h>)
# stap_dds's public headers: Fast DDS's entity headers reach every component.
set(STAP_PCH_DDS ${STAP_PCH_CORE}
    <fastdds/dds/domain/DomainParticipant.hpp> <fastdds/dds/domain/DomainParticipantListener.hpp>
    <fastdds/dds/publisher/DataWriter.hpp> <fastdds/dds/publisher/Publisher.hpp>
    <fastdds/dds/subscriber/DataReader.hpp> <fastdds/dds/subscriber/Subscriber.hpp>
    <fastdds/dds/subscriber/SampleInfo.hpp> <fastdds/dds/topic/Topic.hpp> <fastdds/dds/topic/TypeSupport.hpp>)

# Clang writes the headers' modification times into a PCH unless told not to, and ccache can only reuse a PCH
# (and the objects compiled with it) without them.
function(_stap_pch_flags target)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    target_compile_options(${target} PRIVATE "SHELL:-Xclang -fno-pch-timestamp")
  endif()
endfunction()

# Adds precompiled headers to `target` (nothing when STAP_PCH is OFF).
function(_stap_precompile target)
  if(STAP_PCH AND ARGN)
    target_precompile_headers(${target} PRIVATE ${ARGN})
    _stap_pch_flags(${target})
  endif()
endfunction()

# The first test of a package builds the PCH, the others reuse it (same flags: one gtest_main executable each).
function(_stap_precompile_test target first_test)
  if(NOT STAP_PCH)
    return()
  endif()
  if(target STREQUAL first_test)
    target_precompile_headers(${target} PRIVATE <gtest/gtest.h> <gmock/gmock.h> ${ARGN})
  else()
    target_precompile_headers(${target} REUSE_FROM ${first_test})
  endif()
  _stap_pch_flags(${target})
endfunction()
