<?xml version="1.0"?>
<package format="2">
  <name>wheelchair_launch</name>
  <version>0.1.0</version>
  <description>Launch files, rviz configuration and keyboard teleop for running the stack on the chair and in simulation.</description>
  <maintainer email="dev@wheelchair.local">wheelchair developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>roslaunch</build_depend>
  <exec_depend>wheelchair_hw</exec_depend>
  <exec_depend>wheelchair_sim</exec_depend>
  <exec_depend>slam_plugins</exec_depend>
  <exec_depend>wheelchair_nav</exec_depend>
  <exec_depend>placement_opt</exec_depend>
  <exec_depend>nodelet</exec_depend>
  <exec_depend>rviz</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <test_depend>rostest</test_depend>
</package>
