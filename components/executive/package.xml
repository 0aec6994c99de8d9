<?xml version="1.0"?>
<package format="3">
  <name>executive</name>
  <version>0.1.0</version>
  <description>The entry point for external tools: solve a task, a skeleton in a given scene, or a goal (a TAMP problem or a PDDL goal: candidate skeletons from task_planner_server, the best predicted success executed) by planning through planner_server and executing in sim_server, closed or open loop; progress, cancel and the latched last result; PNG frames of the executed plan.</description>
  <maintainer email="dev@stap.invalid">STAP developers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>stap_cmake</buildtool_depend>
  <depend>stap_dds</depend>
  <depend>stap_planning</depend>
  <depend>stap_render</depend>
  <depend>stap_sim</depend>
  <depend>stap_interfaces</depend>
  <depend>sim_server</depend>
  <depend>planner_server</depend>
  <depend>task_planner_server</depend>
  <depend>perception_server</depend>
  <test_depend>gtest</test_depend>
  <test_depend>skill_server</test_depend>
  <export><build_type>cmake</build_type></export>
</package>
