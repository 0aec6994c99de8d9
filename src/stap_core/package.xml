<?xml version="1.0"?>
<package format="3">
  <name>stap_core</name>
  <version>0.1.0</version>
  <description>STAP core: geometry, object and world state, normalisation, snapshots, configuration loading, errors.</description>
  <maintainer email="dev@stap.invalid">STAP developers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>stap_cmake</buildtool_depend>
  <depend>eigen</depend>
  <depend>yaml-cpp</depend>
  <test_depend>gtest</test_depend>
  <export><build_type>cmake</build_type></export>
</package>
