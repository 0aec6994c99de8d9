<?xml version="1.0"?>
<package format="3">
  <name>task_planner_server</name>
  <version>0.1.0</version>
  <description>PDDL task planning as a component: the skeletons that reach a goal (config/pddl's domains and problems, PDDL text, or a goal over a scene read by the geometric predicate evaluator), with the symbolic state after every step; installs config/pddl.</description>
  <maintainer email="dev@stap.invalid">STAP developers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>stap_cmake</buildtool_depend>
  <depend>stap_dds</depend>
  <depend>stap_symbolic</depend>
  <depend>stap_sim</depend>
  <depend>stap_interfaces</depend>
  <depend>sim_server</depend>
  <test_depend>gtest</test_depend>
  <test_depend>stap_data</test_depend>
  <export><build_type>cmake</build_type></export>
</package>
