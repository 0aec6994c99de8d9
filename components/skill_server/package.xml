<?xml version="1.0"?>
<package format="3">
  <name>skill_server</name>
  <version>0.1.0</version>
  <description>The learned skills as a STAP component: policy actions, and batched rollouts of action plans (or of the policy) through the learned dynamics with per-step Q and uncertainty, from a skill library directory; a latched library info topic.</description>
  <maintainer email="dev@stap.invalid">STAP developers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>stap_cmake</buildtool_depend>
  <depend>stap_dds</depend>
  <depend>stap_nn</depend>
  <depend>stap_interfaces</depend>
  <test_depend>gtest</test_depend>
  <export><build_type>cmake</build_type></export>
</package>
