<?xml version="1.0"?>
<package format="3">
  <name>robot_contract</name>
  <version>0.1.0</version>
  <description>The robot contract: an abstract gtest suite for the primitive-execution services (sim_server's get_world_state, set_world_state, execute_primitive, its failure reasons and latched world_state) that sim_server and a scripted fake robot both pass, so that a real arm's server can replace them without changing the executive.</description>
  <maintainer email="dev@stap.invalid">STAP developers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>stap_cmake</buildtool_depend>
  <depend>stap_dds</depend>
  <depend>stap_sim</depend>
  <depend>stap_interfaces</depend>
  <depend>sim_server</depend>
  <test_depend>gtest</test_depend>
  <export><build_type>cmake</build_type></export>
</package>
