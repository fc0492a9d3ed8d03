<?xml version="1.0"?>
<package format="2">
  <name>slam_plugins</name>
  <version>0.1.0</version>
  <description>
    Interchangeable 2D SLAM backends behind one pluginlib interface (likelihood field,
    particle filter, pose graph, MRPT wrappers), the Slam and LaserMerger nodelets, SLAM
    accuracy metrics, and tools to evaluate backends on real and simulated data.
  </description>
  <maintainer email="dev@wheelchair.local">wheelchair developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>wheelchair_hw</depend>
  <depend>wheelchair_sim</depend>
  <depend>yaml-cpp</depend>
  <depend>eigen</depend>
  <depend>libmrpt-dev</depend>  <!-- slam_mrpt: the mrpt_icp / mrpt_rbpf baselines -->
  <depend>roscpp</depend>
  <depend>rosbag</depend>
  <depend>pluginlib</depend>
  <depend>nodelet</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_msgs</depend>
  <depend>std_srvs</depend>
  <test_depend>rosunit</test_depend>
  <test_depend>rostest</test_depend>

  <export>
    <slam_plugins plugin="${prefix}/plugins.xml"/>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
