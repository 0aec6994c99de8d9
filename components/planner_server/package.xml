<?xml version="1.0"?>
<package format="3">
  <name>planner_server</name>
  <version>0.1.0</version>
  <description>STAP planning as a component: plan a skeleton from a start state (shooting, CEM, greedy, SCOD/LCB policy CEM) with the skills in-process or through skill_server's batched rollouts; progress topic and cancel service.</description>
  <maintainer email="dev@stap.invalid">STAP developers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>stap_cmake</buildtool_depend>
  <depend>stap_dds</depend>
  <depend>stap_planning</depend>
  <depend>stap_interfaces</depend>
  <depend>sim_server</depend>
  <depend>skill_server</depend>
  <test_depend>gtest</test_depend>
  <export><build_type>cmake</build_type></export>
</package>
