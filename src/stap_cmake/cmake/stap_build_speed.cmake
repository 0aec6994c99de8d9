# Build speed, included by stap_conventions.cmake (measured figures: README, "Building by hand").
#
#   STAP_CCACHE (ON)   compile through ccache when it is installed, so that a rebuild from nothing (rm -rf build
#                      install) of unchanged sources takes the cache's answers, in this clone or (without
#                      precompiled headers) in one at another path (CCACHE_BASEDIR is the workspace).
#   STAP_PCH (ON with clang, OFF with GCC)
#                      precompiled headers: stap_add_library(... PCH <header>...) for a library's heavy
#                      third-party headers, and one shared precompiled header per package for its tests
#                      (gtest, gmock and the PCH list given to stap_add_gtests). Worth it with clang, whose PCH
#                      is read lazily; not with GCC, whose .gch files are 120-190 MB and loaded whole by every
#                      TU (a whole clean build took more CPU). `CC=clang CXX=clang++ launch_scripts/setup.sh`
#                      builds with clang.
#   STAP_LLD (ON)      link with lld when it is installed (several times faster than ld.bfd on the tests).

include_guard(GLOBAL)

option(STAP_CCACHE "Compile through ccache when it is installed" ON)
set(_stap_pch_default OFF)
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  set(_stap_pch_default ON)
endif()
option(STAP_PCH "Precompile heavy third-party headers (one PCH per library, one shared by a package's tests)"
       ${_stap_pch_default})
option(STAP_LLD "Link with lld when it is installed" ON)

if(STAP_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(STAP_CCACHE_PROGRAM ccache)
  if(STAP_CCACHE_PROGRAM)
    # Sources compiled with a precompiled header are cacheable only with this sloppiness (ccache manual,
    # "Precompiled headers"); the .gch is new after every clean build, hence the mtime/ctime entries.
    # CCACHE_BASEDIR makes the paths inside the workspace relative (colcon builds every package in
    # <workspace>/build/<package>), so a clone at another path, as CI's clean clone, hits the same entries.
    # Not the sources compiled with a PCH: the PCH's content names its build tree, so they miss at another
    # path (83 of 397 units hit there with clang), but a PCH restored there would still work, as it embeds the
    # files it was built from (_stap_pch_flags). Depend mode: ccache takes the included files from the
    # compiler's own -MD list instead of running the preprocessor once more on every miss, the cost of a build
    # from nothing through ccache.
    get_filename_component(_stap_workspace "${CMAKE_BINARY_DIR}/../.." ABSOLUTE)
    set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env
        CCACHE_SLOPPINESS=pch_defines,time_macros,include_file_mtime,include_file_ctime
        CCACHE_BASEDIR=${_stap_workspace} CCACHE_DEPEND=1 ${STAP_CCACHE_PROGRAM})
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
# (and the objects compiled with it) without them. It also names the absolute path of every file the PCH was
# built from (its cmake_pch.hxx in this build tree among them) and reads them again when it is used; embedded,
# the PCH stands alone, so one restored from the cache after its build tree moved or was deleted still works
# ("could not find file ... referenced by AST file" otherwise).
function(_stap_pch_flags target)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    target_compile_options(${target} PRIVATE "SHELL:-Xclang -fno-pch-timestamp"
                                             "SHELL:-Xclang -fmodules-embed-all-files")
  endif()
endfunction()

# Building a PCH costs about as much CPU as compiling three or four of the sources that use it (clang: 3.4 s for
# sim_server's, which saved 0.9-2.2 s on each of its sources), so targets with fewer sources compile without one.
set(STAP_PCH_MIN_SOURCES 4 CACHE STRING
    "Fewest sources (of a library, a program or one stap_add_gtests call) given a PCH")

# Adds precompiled headers to `target` (nothing when STAP_PCH is OFF or `sources` are too few).
function(_stap_precompile target sources)
  list(LENGTH sources count)
  if(STAP_PCH AND ARGN AND count GREATER_EQUAL STAP_PCH_MIN_SOURCES)
    target_precompile_headers(${target} PRIVATE ${ARGN})
    _stap_pch_flags(${target})
  endif()
endfunction()

# The first test of a package builds the PCH, the others reuse it (same flags: one gtest_main executable each).
# `sources` are all the test sources of that stap_add_gtests call.
function(_stap_precompile_test target first_test sources)
  list(LENGTH sources count)
  if(NOT STAP_PCH OR count LESS STAP_PCH_MIN_SOURCES)
    return()
  endif()
  if(target STREQUAL first_test)
    target_precompile_headers(${target} PRIVATE <gtest/gtest.h> <gmock/gmock.h> ${ARGN})
  else()
    target_precompile_headers(${target} REUSE_FROM ${first_test})
  endif()
  _stap_pch_flags(${target})
endfunction()
