<!-- The stack on the real chair: the HAL (wheelchair_hw/Hw: RPLidars over serial, the CAN base
     over SLCAN or SocketCAN) from a hardware YAML, SLAM, navigation and optional exploration,
     in one nodelet manager. ROS is bound to this machine (ROS_HOSTNAME localhost) unless
     ros_hostname is given, e.g. the chair's address on a network rviz should reach.
       roslaunch wheelchair_launch onboard.launch hardware:=$(rospack find wheelchair_launch)/config/hardware.yaml
       roslaunch wheelchair_launch onboard.launch hardware:=/etc/wheelchair/hw.yaml explore:=true
     hardware_overrides (YAML text) changes single keys of the hardware YAML, e.g. the devices:
       roslaunch wheelchair_launch onboard.launch hardware_overrides:="{base: {device: /dev/ttyACM0}}" -->
<launch>
  <arg name="hardware" default="$(find wheelchair_launch)/config/hardware.yaml"/>  <!-- Hw parameters -->
  <arg name="hardware_overrides" default=""/>  <!-- Hw parameters loaded after the hardware YAML -->
  <arg name="sensors" default="$(find placement_opt)/config/intellwheels_baseline.yaml"/>  <!-- LiDAR mounts -->
  <arg name="model" default=""/>
  <arg name="scan_topics" default="[laser_front_right/scan, laser_back_left/scan]"/>
  <arg name="slam" default="likelihood_field"/>
  <arg name="slam_config" default="$(find slam_plugins)/config/chair.yaml"/>
  <arg name="merge" default="false"/>
  <arg name="planner" default="ompl"/>
  <arg name="explore" default="false"/>
  <arg name="explore_time_limit" default="0"/>
  <arg name="map_file" default="$(env HOME)/wheelchair_map"/>
  <arg name="ros_hostname" default="localhost"/>
  <arg name="manager" default="wheelchair_manager"/>

  <env name="ROS_HOSTNAME" value="$(arg ros_hostname)"/>
  <param name="use_sim_time" value="false"/>
  <param name="robot_description" command="$(eval 'rosrun wheelchair_hw write_urdf --sensors ' + arg('sensors')
      + ((' --model ' + arg('model')) if arg('model') else ''))"/>

  <include file="$(find wheelchair_hw)/launch/hw.launch">
    <arg name="backend" value="real"/>
    <arg name="config" value="$(arg hardware)"/>
    <arg name="overrides" value="$(arg hardware_overrides)"/>
    <arg name="sensors" value="$(arg sensors)"/>
    <arg name="model" value="$(arg model)"/>
    <arg name="manager" value="$(arg manager)"/>
  </include>
  <include file="$(find wheelchair_launch)/launch/stack.launch">
    <arg name="scan_topics" value="$(arg scan_topics)"/>
    <arg name="slam" value="$(arg slam)"/>
    <arg name="slam_config" value="$(arg slam_config)"/>
    <arg name="merge" value="$(arg merge)"/>
    <arg name="planner" value="$(arg planner)"/>
    <arg name="explore" value="$(arg explore)"/>
    <arg name="explore_time_limit" value="$(arg explore_time_limit)"/>
    <arg name="map_file" value="$(arg map_file)"/>
    <arg name="manager" value="$(arg manager)"/>
  </include>
</launch>
