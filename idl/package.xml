<?xml version="1.0"?>
<package format="3">
  <name>stap_interfaces</name>
  <version>0.1.0</version>
  <description>STAP DDS types (IDL compiled by fastddsgen) with YAML converters and a run-time type registry.</description>
  <maintainer email="dev@stap.invalid">STAP developers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>stap_cmake</buildtool_depend>
  <buildtool_depend>fastddsgen</buildtool_depend>
  <depend>fastrtps</depend>
  <depend>yaml-cpp</depend>
  <test_depend>gtest</test_depend>
  <export><build_type>cmake</build_type></export>
</package>
