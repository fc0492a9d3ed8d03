<?xml version="1.0"?>
<package format="2">
  <name>wheelchair_tests</name>
  <version>0.1.0</version>
  <description>Rostests of the deployed graph: the full stack driving a circuit in simulation, exploration, rviz under Xvfb, the onboard profile on the device emulators, the placement optimisation.</description>
  <maintainer email="dev@wheelchair.local">wheelchair developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <test_depend>rostest</test_depend>
  <test_depend>wheelchair_launch</test_depend>
  <test_depend>wheelchair_nav</test_depend>
  <test_depend>rospy</test_depend>
  <test_depend>tf2_ros</test_depend>
  <test_depend>nav_msgs</test_depend>
  <test_depend>geometry_msgs</test_depend>
  <test_depend>rviz</test_depend>
  <test_depend>wheelchair_hw</test_depend>
  <test_depend>placement_opt</test_depend>
  <test_depend>sensor_msgs</test_depend>
  <test_depend>python3-yaml</test_depend>
</package>
