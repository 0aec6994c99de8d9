<?xml version="1.0"?>
<package format="3">
  <name>stap_nn</name>
  <version>0.1.0</version>
  <description>STAP learning: float32 MLPs in Eigen with hand-written backward passes, Adam, safetensors model files with a JSON manifest, replay buffers, and SAC for single-step skills.</description>
  <maintainer email="dev@stap.invalid">STAP developers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>stap_cmake</buildtool_depend>
  <depend>stap_core</depend>
  <depend>stap_cli</depend>
  <depend>eigen</depend>
  <depend>nlohmann-json-dev</depend>
  <test_depend>gtest</test_depend>
  <test_depend>benchmark</test_depend>
  <export><build_type>cmake</build_type></export>
</package>
