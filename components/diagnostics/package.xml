<?xml version="1.0"?>
<package format="3">
  <name>diagnostics</name>
  <version>0.1.0</version>
  <description>Diagnostics components: an echo server and a relay, to check a graph and measure round trips.</description>
  <maintainer email="dev@stap.invalid">STAP developers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>stap_cmake</buildtool_depend>
  <depend>stap_dds</depend>
  <test_depend>gtest</test_depend>
  <export><build_type>cmake</build_type></export>
</package>
