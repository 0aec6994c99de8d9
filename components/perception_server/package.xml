<?xml version="1.0"?>
<package format="3">
  <name>perception_server</name>
  <version>0.1.0</version>
  <description>The cell camera's perception as a component: frames from an image directory, a video (OpenCV VideoCapture, V4L2 devices alike) or the image topic, through stap_perception (AprilTags, colour), to the latched world_state (PerceptionResult) and the perceive service, with a debug overlay on request.</description>
  <maintainer email="dev@stap.invalid">STAP developers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>stap_cmake</buildtool_depend>
  <depend>stap_dds</depend>
  <depend>stap_perception</depend>
  <depend>stap_interfaces</depend>
  <depend>sim_server</depend>
  <depend>libopencv-dev</depend>
  <test_depend>stap_sim</test_depend>
  <test_depend>gtest</test_depend>
  <export><build_type>cmake</build_type></export>
</package>
