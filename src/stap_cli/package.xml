<?xml version="1.0"?>
<package format="3">
  <name>stap_cli</name>
  <version>0.1.0</version>
  <description>STAP command-line conventions on CLI11: help with defaults and ranges, version, exit statuses, shared options.</description>
  <maintainer email="dev@stap.invalid">STAP developers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>stap_cmake</buildtool_depend>
  <depend>stap_core</depend>
  <build_depend>libcli11-dev</build_depend>
  <test_depend>gtest</test_depend>
  <export><build_type>cmake</build_type></export>
</package>
