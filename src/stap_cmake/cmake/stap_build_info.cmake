# Writes the build-info header of a package: run by the <package>_build_info target on every build
# (cmake -P), so that the git revision is the one of the build, not of the last configure. The header is
# rewritten only when its content changes, so an unchanged revision recompiles nothing.
#
#   cmake -DOUTPUT=<file> -DSOURCE_DIR=<dir> -DBUILD_TYPE=<type> [-DGIT_EXECUTABLE=<git>] -P stap_build_info.cmake
#
# The header defines STAP_BUILD_GIT_REVISION (the commit, "-dirty" when tracked files differ from it, "unknown"
# outside a git checkout) and STAP_BUILD_TYPE (CMAKE_BUILD_TYPE, "unspecified" when empty).

set(revision "unknown")
if(GIT_EXECUTABLE)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse HEAD WORKING_DIRECTORY ${SOURCE_DIR}
    OUTPUT_VARIABLE head OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE head_rc ERROR_QUIET)
  if(head_rc EQUAL 0)
    set(revision "${head}")
    execute_process(COMMAND ${GIT_EXECUTABLE} diff --quiet HEAD WORKING_DIRECTORY ${SOURCE_DIR}
      RESULT_VARIABLE dirty ERROR_QUIET)
    if(NOT dirty EQUAL 0)
      string(APPEND revision "-dirty")
    endif()
  endif()
endif()
if(NOT BUILD_TYPE)
  set(BUILD_TYPE "unspecified")
endif()

set(content "// Generated at build time by stap_cmake's stap_build_info.cmake; do not edit.
#pragma once
#define STAP_BUILD_GIT_REVISION \"${revision}\"
#define STAP_BUILD_TYPE \"${BUILD_TYPE}\"
")
set(previous "")
if(EXISTS ${OUTPUT})
  file(READ ${OUTPUT} previous)
endif()
if(NOT previous STREQUAL content)
  file(WRITE ${OUTPUT} "${content}")
endif()
