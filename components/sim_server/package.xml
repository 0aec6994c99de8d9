<?xml version="1.0"?>
<package format="3">
  <name>sim_server</name>
  <version>0.1.0</version>
  <description>The simulated tabletop cell as a STAP component: reset, get/set world state, execute primitives.</description>
  <maintainer email="dev@stap.invalid">STAP developers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>stap_cmake</buildtool_depend>
  <depend>stap_dds</depend>
  <depend>stap_sim</depend>
  <test_depend>gtest</test_depend>
  <export><build_type>cmake</build_type></export>
</package>
