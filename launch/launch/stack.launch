<!-- SLAM and navigation on scans, odometry and tf from the chair (real or simulated), loaded
     into an existing nodelet manager; sim.launch and onboard.launch include it. -->
<launch>
  <arg name="scan_topics" default="[laser/scan]"/>
  <arg name="slam" default="likelihood_field"/>
  <arg name="slam_config" default="$(find slam_plugins)/config/chair.yaml"/>
  <arg name="merge" default="false"/>
  <arg name="planner" default="ompl"/>
  <arg name="explore" default="false"/>
  <arg name="explore_time_limit" default="0"/>
  <arg name="map_file" default="slam_map"/>    <!-- base path for rosservice call /slam/save_map -->
  <arg name="manager"/>

  <include file="$(find slam_plugins)/launch/slam.launch">
    <arg name="plugin" value="$(arg slam)"/>
    <arg name="config" value="$(arg slam_config)"/>
    <arg name="scan_topics" value="$(arg scan_topics)"/>
    <arg name="merge" value="$(arg merge)"/>
    <arg name="map_update_interval" value="2.0"/>
    <arg name="map_file" value="$(arg map_file)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="start_manager" value="false"/>
  </include>
  <include file="$(find wheelchair_nav)/launch/move_base.launch">
    <arg name="planner" value="$(arg planner)"/>
    <arg name="explore" value="$(arg explore)"/>
    <arg name="explore_time_limit" value="$(arg explore_time_limit)"/>
    <arg name="scan_topics" value="$(arg scan_topics)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="start_manager" value="false"/>
  </include>
</launch>
