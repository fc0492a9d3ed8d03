<?xml version="1.0"?>
<package format="2">
  <name>wheelchair_nav</name>
  <version>0.1.0</version>
  <description>Navigation for the wheelchair: costmap, OMPL global planner, local controller, recovery and frontier exploration.</description>
  <maintainer email="dev@wheelchair.local">wheelchair developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>wheelchair_hw</depend>
  <depend>wheelchair_sim</depend>
  <depend>slam_plugins</depend>
  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>tf2_ros</depend>
  <depend>actionlib</depend>
  <depend>move_base_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>std_msgs</depend>
  <test_depend>rostest</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
