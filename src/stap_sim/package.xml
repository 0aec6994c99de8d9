<?xml version="1.0"?>
<package format="3">
  <name>stap_sim</name>
  <version>0.1.0</version>
  <description>STAP simulator: the ODE table world, the kinematically driven Panda arm and Robotiq gripper, the Pick/Place/Pull/Push primitives with the reference success rules, and their training-time heuristics.</description>
  <maintainer email="dev@stap.invalid">STAP developers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>stap_cmake</buildtool_depend>
  <depend>stap_core</depend>
  <depend>stap_cli</depend>
  <depend>stap_motion</depend>
  <depend>eigen</depend>
  <depend>libode-dev</depend>
  <test_depend>gtest</test_depend>
  <test_depend>benchmark</test_depend>
  <export><build_type>cmake</build_type></export>
</package>
