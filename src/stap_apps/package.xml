<?xml version="1.0"?>
<package format="3">
  <name>stap_apps</name>
  <version>0.1.0</version>
  <description>Command-line programs that join the STAP libraries. stap_sim: scene generation for the tasks and training distributions (sample); run (execute a skeleton with rendering). stap_train: SAC training of the skills (skill). stap_data: labelled-execution datasets (generate, summary).</description>
  <maintainer email="dev@stap.invalid">STAP developers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>stap_cmake</buildtool_depend>
  <depend>stap_core</depend>
  <depend>stap_cli</depend>
  <depend>stap_sim</depend>
  <depend>stap_render</depend>
  <depend>stap_nn</depend>
  <depend>stap_planning</depend>
  <depend>stap_data</depend>
  <depend>stap_symbolic</depend>
  <depend>task_planner_server</depend>
  <export><build_type>cmake</build_type></export>
</package>
