<?xml version="1.0"?>
<package format="3">
  <name>stap_load</name>
  <version>0.1.0</version>
  <description>Load generator: many clients of executive/solve and skills/rollout at once; checks one reply per request, measures latency, throughput and the components' resident memory.</description>
  <maintainer email="dev@stap.invalid">STAP developers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>stap_cmake</buildtool_depend>
  <depend>stap_dds</depend>
  <depend>stap_cli</depend>
  <test_depend>gtest</test_depend>
  <export><build_type>cmake</build_type></export>
</package>
