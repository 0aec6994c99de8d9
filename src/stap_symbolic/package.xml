<?xml version="1.0"?>
<package format="3">
  <name>stap_symbolic</name>
  <version>0.1.0</version>
  <description>STAP symbolic: a PDDL parser, grounding without relevance pruning, the reference's lazy skeleton enumeration, A* (blind, h_add) and a plan validator; the stap_symbolic command. No DDS.</description>
  <maintainer email="dev@stap.invalid">STAP developers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>stap_cmake</buildtool_depend>
  <depend>stap_core</depend>
  <depend>stap_cli</depend>
  <test_depend>gtest</test_depend>
  <test_depend>libbenchmark-dev</test_depend>
  <export><build_type>cmake</build_type></export>
</package>
