<?xml version="1.0"?>
<package format="2">
  <name>wheelchair_sim</name>
  <version>0.1.0</version>
  <description>
    Fast, deterministic 2D simulation of the wheelchair: worlds from map_server maps,
    OctoMaps and corrected laser logs, multi-LiDAR ray casting, differential drive with
    odometry noise models, circuits, a lockstep core and a Sim nodelet.
  </description>
  <maintainer email="dev@wheelchair.local">wheelchair developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>wheelchair_hw</depend>
  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>rosbag</depend>
  <depend>roslib</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>rosgraph_msgs</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_msgs</depend>
  <depend>octomap</depend>
  <depend>zlib</depend>
  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>mrpt2</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
    <wheelchair_hw plugin="${prefix}/driver_backends.xml"/>
  </export>
</package>
