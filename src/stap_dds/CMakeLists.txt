cmake_minimum_required(VERSION 3.16)
project(stap_dds VERSION 0.1.0 LANGUAGES CXX)

# The DDS runtime every STAP component uses: participants from the project's XML profiles, typed pub/sub with
# the QoS presets, services over topic pairs, the component base (lifecycle, parameters, heartbeat), the
# component registry, standalone mains and the component container. It knows nothing of robotics.

find_package(stap_cmake REQUIRED)
find_package(stap_core REQUIRED)
find_package(stap_interfaces REQUIRED)
find_package(stap_cli REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(Threads REQUIRED)

set(PROFILE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../../config/dds)
stap_add_library(stap_dds
  SOURCES src/participant.cpp src/qos.cpp src/names.cpp src/service_status.cpp src/client_id.cpp
          src/parameters.cpp src/component.cpp src/component_registry.cpp src/component_main.cpp
          src/reply_gate.cpp src/security.cpp src/server_watch.cpp
  PUBLIC_DEPS stap_interfaces::stap_interfaces stap_core::stap_core stap_cli::stap_cli fastrtps Threads::Threads
    ${CMAKE_DL_LIBS}
  PCH ${STAP_PCH_DDS})
target_compile_definitions(stap_dds PRIVATE
  STAP_DDS_INSTALLED_PROFILES_FILE="${CMAKE_INSTALL_PREFIX}/share/stap_dds/dds/loopback.xml"
  STAP_DDS_SOURCE_PROFILES_FILE="${PROFILE_DIR}/loopback.xml")
install(FILES ${PROFILE_DIR}/loopback.xml ${PROFILE_DIR}/lan.xml ${PROFILE_DIR}/cyclone_loopback.xml
  ${PROFILE_DIR}/loopback_udp.xml
  DESTINATION share/stap_dds/dds)

stap_add_executable(stap_container SOURCES src/container_main.cpp LIBS stap_dds)

include(CTest)
stap_add_gtests(
  SOURCES test/test_pub_sub.cpp test/test_service.cpp test/test_component.cpp test/test_component_starting.cpp
          test/test_discovery.cpp
          test/test_parameters.cpp test/test_service_death.cpp test/test_server_watch.cpp
  LIBS stap_dds
  TIMEOUT 120)
if(BUILD_TESTING)
  # Also run by .ci/run in the host network namespace, where a real interface exists to leak to.
  install(TARGETS test_discovery RUNTIME DESTINATION lib/stap_dds)

  # A client written with Eclipse Cyclone DDS (C, types from the installed IDL by idlc): single-shot calls from
  # another vendor. Installed for the system tests (a Cyclone client of executive/solve).
  enable_language(C)
  find_package(CycloneDDS REQUIRED)
  get_filename_component(STAP_IDL_DIR "${stap_interfaces_DIR}/../msg" ABSOLUTE)
  idlc_generate(TARGET stap_cyclone_types
    FILES ${STAP_IDL_DIR}/Common.idl ${STAP_IDL_DIR}/Diagnostics.idl ${STAP_IDL_DIR}/World.idl
          ${STAP_IDL_DIR}/Planner.idl
    INCLUDES ${STAP_IDL_DIR})
  add_executable(cyclone_service_client test/cyclone_service_client.c)
  target_link_libraries(cyclone_service_client PRIVATE stap_cyclone_types CycloneDDS::ddsc)
  install(TARGETS cyclone_service_client RUNTIME DESTINATION lib/stap_dds)

  # Not through stap_add_gtests: the whole binary runs in a private network namespace with only loopback.
  add_executable(test_cyclone_client test/test_cyclone_client.cpp)
  target_link_libraries(test_cyclone_client PRIVATE stap_dds GTest::gtest GTest::gtest_main)
  _stap_apply_flags(test_cyclone_client)
  target_compile_definitions(test_cyclone_client PRIVATE
    STAP_CYCLONE_CLIENT="$<TARGET_FILE:cyclone_service_client>"
    STAP_CYCLONE_CONFIG="${PROFILE_DIR}/cyclone_loopback.xml")
  add_test(NAME cyclone_single_shot
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test/in_loopback_namespace.sh $<TARGET_FILE:test_cyclone_client>)
  set_tests_properties(cyclone_single_shot PROPERTIES TIMEOUT 240)

  # DDS Security with keystores from launch_scripts/security.sh (openssl); the wire check captures with tcpdump.
  add_executable(test_security test/test_security.cpp)
  target_link_libraries(test_security PRIVATE stap_dds GTest::gtest GTest::gtest_main)
  _stap_apply_flags(test_security)
  target_compile_definitions(test_security PRIVATE
    STAP_SECURITY_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/../../launch_scripts/security.sh"
    STAP_UDP_PROFILES="${PROFILE_DIR}/loopback_udp.xml")
  gtest_discover_tests(test_security DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 120)
endif()

stap_add_benchmark(bench_service_round_trip SOURCES bench/bench_service_round_trip.cpp LIBS stap_dds)

stap_install_package(DEPENDENCIES stap_core stap_interfaces stap_cli fastrtps Threads)
