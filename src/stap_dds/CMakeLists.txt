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
  PUBLIC_DEPS stap_interfaces::stap_interfaces stap_core::stap_core stap_cli::stap_cli fastrtps Threads::Threads
    ${CMAKE_DL_LIBS}
  PCH ${STAP_PCH_DDS})
target_compile_definitions(stap_dds PRIVATE
  STAP_DDS_INSTALLED_PROFILES_FILE="${CMAKE_INSTALL_PREFIX}/share/stap_dds/dds/loopback.xml"
  STAP_DDS_SOURCE_PROFILES_FILE="${PROFILE_DIR}/loopback.xml")
install(FILES ${PROFILE_DIR}/loopback.xml ${PROFILE_DIR}/lan.xml DESTINATION share/stap_dds/dds)

stap_add_executable(stap_container SOURCES src/container_main.cpp LIBS stap_dds)

include(CTest)
stap_add_gtests(
  SOURCES test/test_pub_sub.cpp test/test_service.cpp test/test_component.cpp test/test_discovery.cpp
          test/test_parameters.cpp
  LIBS stap_dds
  TIMEOUT 120)
if(BUILD_TESTING)
  # Also run by .ci/run in the host network namespace, where a real interface exists to leak to.
  install(TARGETS test_discovery RUNTIME DESTINATION lib/stap_dds)
endif()

stap_add_benchmark(bench_service_round_trip SOURCES bench/bench_service_round_trip.cpp LIBS stap_dds)

stap_install_package(DEPENDENCIES stap_core stap_interfaces stap_cli fastrtps Threads)
