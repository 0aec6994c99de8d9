<?xml version="1.0"?>
<package format="3">
  <name>stap_cmake</name>
  <version>0.1.0</version>
  <description>CMake conventions shared by the STAP packages (flags, install/export, gtest and benchmark helpers).</description>
  <maintainer email="dev@stap.invalid">STAP developers</maintainer>
  <license>Apache-2.0</license>
  <export><build_type>cmake</build_type></export>
</package>
