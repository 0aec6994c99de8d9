<?xml version="1.0"?>
<package format="3">
  <name>stapctl</name>
  <version>0.1.0</version>
  <description>Command-line introspection of a STAP graph: list, topics, echo, call, param, lifecycle.</description>
  <maintainer email="dev@stap.invalid">STAP developers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>stap_cmake</buildtool_depend>
  <depend>stap_dds</depend>
  <depend>stap_cli</depend>
  <export><build_type>cmake</build_type></export>
</package>
