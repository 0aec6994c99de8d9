<?xml version="1.0"?>
<package format="3">
  <name>stap_data</name>
  <version>0.1.0</version>
  <description>Labelled-execution datasets for the skills: symbolic states and valid calls, scene sampling, the dataset action sampler, execution in the simulator, balanced deterministic shards.</description>
  <maintainer email="dev@stap.invalid">STAP developers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>stap_cmake</buildtool_depend>
  <depend>stap_sim</depend>
  <depend>stap_nn</depend>
  <test_depend>gtest</test_depend>
  <export><build_type>cmake</build_type></export>
</package>
