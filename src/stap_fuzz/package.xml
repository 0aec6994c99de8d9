<?xml version="1.0"?>
<package format="3">
  <name>stap_fuzz</name>
  <version>0.1.0</version>
  <description>Fuzz targets for every decoder and validator of outside bytes (request CDR, service requests, YAML, model files, shards, PDDL); the committed corpora replayed as tests, libFuzzer builds by launch_scripts/fuzz.sh.</description>
  <maintainer email="dev@stap.invalid">STAP developers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>stap_cmake</buildtool_depend>
  <depend>fastrtps</depend>
  <depend>nlohmann-json-dev</depend>
  <depend>stap_interfaces</depend>
  <depend>stap_core</depend>
  <depend>stap_dds</depend>
  <depend>stap_nn</depend>
  <depend>stap_sim</depend>
  <depend>stap_symbolic</depend>
  <depend>stap_planning</depend>
  <depend>sim_server</depend>
  <depend>skill_server</depend>
  <depend>planner_server</depend>
  <depend>motion_server</depend>
  <depend>executive</depend>
  <depend>task_planner_server</depend>
  <depend>stap_perception</depend>
  <depend>libopencv-dev</depend>
  <export><build_type>cmake</build_type></export>
</package>
