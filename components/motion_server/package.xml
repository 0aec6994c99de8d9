<?xml version="1.0"?>
<package format="3">
  <name>motion_server</name>
  <version>0.1.0</version>
  <description>Collision-free transit motion for the Panda as a STAP component: plan_transit from start joints to goal joints or an end-effector pose in a tabletop scene, with an optional carried object; OMPL planning, a timed trajectory, a status.</description>
  <maintainer email="dev@stap.invalid">STAP developers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>stap_cmake</buildtool_depend>
  <depend>stap_dds</depend>
  <depend>stap_motion</depend>
  <depend>stap_cli</depend>
  <depend>stap_interfaces</depend>
  <!-- Only for demo/transit_render_demo.cpp, which is skipped when stap_render is absent. -->
  <build_depend>stap_render</build_depend>
  <test_depend>gtest</test_depend>
  <export><build_type>cmake</build_type></export>
</package>
