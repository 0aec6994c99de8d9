<?xml version="1.0"?>
<package format="3">
  <name>stap_motion</name>
  <version>0.1.0</version>
  <description>STAP motion: the Franka Panda + Robotiq 2F-85 model (kinematics, Jacobian, link and gripper geometry), inverse kinematics, collision checking (ODE colliders) and OMPL transit planning with time parameterisation.</description>
  <maintainer email="dev@stap.invalid">STAP developers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>stap_cmake</buildtool_depend>
  <depend>stap_core</depend>
  <depend>eigen</depend>
  <depend>libode-dev</depend>
  <depend>libompl-dev</depend>
  <build_depend>benchmark</build_depend>
  <test_depend>gtest</test_depend>
  <export><build_type>cmake</build_type></export>
</package>
