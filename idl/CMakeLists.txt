cmake_minimum_required(VERSION 3.16)
project(stap_interfaces VERSION 0.1.0 LANGUAGES CXX)

# The DDS types of STAP. fastddsgen turns msg/*.idl into C++ types and TopicDataTypes at build time (without
# -typeobject: no vendor-only type objects on the wire); generate_yaml_codec.py adds YAML converters and a
# run-time type registry for tools.

find_package(stap_cmake REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
find_program(FASTDDSGEN_EXECUTABLE fastddsgen REQUIRED)

set(IDL_NAMES Common Component Diagnostics World Simulator Planner Motion Skills TaskPlanner SolveV2 Perception)
set(GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated/stap_interfaces/msg)
set(CODEC_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated/stap_interfaces)

set(IDL_FILES)
set(GEN_SOURCES)
set(GEN_HEADERS)
foreach(name ${IDL_NAMES})
  list(APPEND IDL_FILES ${CMAKE_CURRENT_SOURCE_DIR}/msg/${name}.idl)
endforeach()
foreach(name ${IDL_NAMES})
  set(outputs ${GEN_DIR}/${name}.cxx ${GEN_DIR}/${name}PubSubTypes.cxx ${GEN_DIR}/${name}.h ${GEN_DIR}/${name}PubSubTypes.h)
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${GEN_DIR}
    COMMAND ${FASTDDSGEN_EXECUTABLE} -replace -I ${CMAKE_CURRENT_SOURCE_DIR}/msg -d ${GEN_DIR}
            ${CMAKE_CURRENT_SOURCE_DIR}/msg/${name}.idl
    DEPENDS ${IDL_FILES}
    COMMENT "fastddsgen: ${name}.idl"
    VERBATIM)
  list(APPEND GEN_SOURCES ${GEN_DIR}/${name}.cxx ${GEN_DIR}/${name}PubSubTypes.cxx)
  list(APPEND GEN_HEADERS ${GEN_DIR}/${name}.h ${GEN_DIR}/${name}PubSubTypes.h)
endforeach()

add_custom_command(
  OUTPUT ${CODEC_DIR}/yaml_codec.hpp ${CODEC_DIR}/yaml_codec.cpp
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/generate_yaml_codec.py ${CODEC_DIR} ${IDL_FILES}
  DEPENDS ${IDL_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/generate_yaml_codec.py
  COMMENT "YAML codec and type registry for the STAP IDL"
  VERBATIM)

add_library(stap_interfaces SHARED ${GEN_SOURCES} ${CODEC_DIR}/yaml_codec.cpp src/type_registry.cpp)
add_library(stap_interfaces::stap_interfaces ALIAS stap_interfaces)
# Generated code includes its siblings by bare name ("Common.h"), so the msg directory is an include root too.
target_include_directories(stap_interfaces PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>
  $<BUILD_INTERFACE:${GEN_DIR}>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>
  $<INSTALL_INTERFACE:include/stap_interfaces/msg>)
target_include_directories(stap_interfaces PRIVATE ${CODEC_DIR})
target_link_libraries(stap_interfaces PUBLIC fastrtps fastcdr yaml-cpp)
# What every generated source parses (stap_cmake's STAP_PCH).
_stap_precompile(stap_interfaces <array> <bitset> <map> <string> <utility> <vector> <fastcdr/Cdr.h>
  <fastcdr/FastBuffer.h> <fastcdr/exceptions/BadParamException.h> <fastdds/dds/topic/TopicDataType.hpp>
  <fastrtps/utils/fixed_size_string.hpp> <fastrtps/utils/md5.h> <yaml-cpp/yaml.h>)
install(TARGETS stap_interfaces EXPORT stap_interfacesTargets LIBRARY DESTINATION lib INCLUDES DESTINATION include)
install(FILES ${GEN_HEADERS} DESTINATION include/stap_interfaces/msg)
install(FILES ${CODEC_DIR}/yaml_codec.hpp DESTINATION include/stap_interfaces)
install(FILES ${IDL_FILES} DESTINATION share/stap_interfaces/msg)

include(CTest)
stap_add_gtests(SOURCES test/test_yaml_codec.cpp LIBS stap_interfaces)

stap_install_package(DEPENDENCIES fastcdr fastrtps yaml-cpp)
