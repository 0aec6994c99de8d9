<?xml version="1.0"?>
<package format="3">
  <name>stap_perception</name>
  <version>0.1.0</version>
  <description>STAP perception: pinhole camera with distortion (ROS camera YAML), AprilTag detection and tag poses (libapriltag), HSV segmentation and box fitting, a world state with confidences; a synthetic camera with a noise model.</description>
  <maintainer email="dev@stap.invalid">STAP developers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>stap_cmake</buildtool_depend>
  <depend>stap_core</depend>
  <depend>stap_motion</depend>
  <depend>stap_sim</depend>
  <depend>stap_cli</depend>
  <depend>eigen</depend>
  <depend>libopencv-dev</depend>
  <depend>libapriltag-dev</depend>
  <depend>yaml-cpp</depend>
  <test_depend>gtest</test_depend>
  <test_depend>benchmark</test_depend>
  <export><build_type>cmake</build_type></export>
</package>
