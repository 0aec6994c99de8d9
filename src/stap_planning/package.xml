<?xml version="1.0"?>
<package format="3">
  <name>stap_planning</name>
  <version>0.1.0</version>
  <description>STAP planning: the product-of-Q objective along learned-dynamics rollouts, shooting and CEM planners (random and policy initialised), greedy, the simulator oracle, SCOD filtering, a lower-confidence-bound objective, closed-loop execution.</description>
  <maintainer email="dev@stap.invalid">STAP developers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>stap_cmake</buildtool_depend>
  <depend>stap_nn</depend>
  <test_depend>gtest</test_depend>
  <export><build_type>cmake</build_type></export>
</package>
