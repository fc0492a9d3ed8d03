<?xml version="1.0"?>
<package format="2">
  <name>slam_plugins</name>
  <version>0.1.0</version>
  <description>Interchangeable 2D SLAM backends behind one pluginlib interface, and SLAM accuracy metrics.</description>
  <maintainer email="dev@wheelchair.local">wheelchair developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
</package>
