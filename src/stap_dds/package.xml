<?xml version="1.0"?>
<package format="3">
  <name>stap_dds</name>
  <version>0.1.0</version>
  <description>STAP DDS runtime: loopback participants, typed pub/sub, services, component base, container.</description>
  <maintainer email="dev@stap.invalid">STAP developers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>stap_cmake</buildtool_depend>
  <depend>stap_core</depend>
  <depend>stap_cli</depend>
  <depend>stap_interfaces</depend>
  <depend>fastrtps</depend>
  <test_depend>gtest</test_depend>
  <export><build_type>cmake</build_type></export>
</package>
