<?xml version="1.0"?>
<package format="2">
  <name>placement_opt</name>
  <version>0.1.0</version>
  <description>
    The LiDAR placement optimiser: the state space of sensor placements and configurations,
    a simulation-in-the-loop SLAM objective, optimisers (the dissertation's hill-climber and
    others), a resumable SQLite store, reports, and an Optimiser nodelet.
  </description>
  <maintainer email="dev@wheelchair.local">wheelchair developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>wheelchair_hw</depend>
  <depend>wheelchair_sim</depend>
  <depend>slam_plugins</depend>
  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>std_msgs</depend>
  <depend>visualization_msgs</depend>
  <exec_depend>rviz</exec_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>rostest</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
