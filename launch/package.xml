<?xml version="1.0"?>
<package format="2">
  <name>wheelchair_launch</name>
  <version>0.1.0</version>
  <description>Launch files, rviz configuration and teleop for running the stack on the chair and in simulation.</description>
  <maintainer email="dev@wheelchair.local">wheelchair developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
</package>
