<?xml version="1.0"?>
<package format="3">
  <name>stap_system_tests</name>
  <version>0.1.0</version>
  <description>System tests that launch STAP component graphs and check their output.</description>
  <maintainer email="dev@stap.invalid">STAP developers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>stap_cmake</buildtool_depend>
  <test_depend>stap_dds</test_depend>
  <test_depend>diagnostics</test_depend>
  <test_depend>stapctl</test_depend>
  <test_depend>sim_server</test_depend>
  <test_depend>skill_server</test_depend>
  <test_depend>planner_server</test_depend>
  <test_depend>executive</test_depend>
  <test_depend>task_planner_server</test_depend>
  <test_depend>motion_server</test_depend>
  <test_depend>perception_server</test_depend>
  <test_depend>stap_perception</test_depend>
  <test_depend>stap_render</test_depend>
  <test_depend>stap_apps</test_depend>
  <test_depend>stap_load</test_depend>
  <export><build_type>cmake</build_type></export>
</package>
