<?xml version="1.0"?>
<package format="2">
  <name>wheelchair_hw</name>
  <version>0.1.0</version>
  <description>
    The wheelchair's common vocabulary (poses, sensor mounts, scans, driver interfaces),
    its geometric model and URDF, and the hardware abstraction layer.
  </description>
  <maintainer email="dev@wheelchair.local">wheelchair developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>yaml-cpp</depend>
  <depend>libpng-dev</depend>
  <depend>roscpp</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>tf2_msgs</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>tf2_ros</depend>
  <depend>std_msgs</depend>
  <test_depend>urdfdom</test_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>rostest</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
