<?xml version="1.0"?>
<package format="3">
  <name>stap_render</name>
  <version>0.1.0</version>
  <description>STAP render: pictures of table scenes and executed skill sequences (top and oblique views, the arm, traces) as OpenCV images and PNG files.</description>
  <maintainer email="dev@stap.invalid">STAP developers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>stap_cmake</buildtool_depend>
  <depend>stap_core</depend>
  <depend>stap_motion</depend>
  <depend>stap_cli</depend>
  <depend>eigen</depend>
  <depend>libopencv-dev</depend>
  <test_depend>gtest</test_depend>
  <export><build_type>cmake</build_type></export>
</package>
