<!-- SLAM on LaserScan topics with odometry from tf: the Slam nodelet (any backend),
     optionally behind a LaserMerger. Publishes map -> odom, /map, /slam/pose, /slam/path;
     rosservice call /slam/save_map writes map_file.{yaml,pgm,wcmap}.
     roslaunch slam_plugins slam.launch scan_topics:="[front/scan, back/scan]"
     roslaunch slam_plugins slam.launch plugin:=likelihood_field config:=/path/slam.yaml merge:=true
     With the simulator: roslaunch wheelchair_sim sim.launch, then this with start_manager:=false
     manager:=sim_manager to run both in one process. -->
<launch>
  <arg name="plugin" default=""/>               <!-- empty: the config's, else likelihood_field -->
  <arg name="scan_topics" default="[scan]"/>    <!-- YAML list of LaserScan topics -->
  <!-- SLAM YAML (SlamConfig keys) loaded into ~; by default the chair's (an odometry prior) -->
  <arg name="config" default="$(find slam_plugins)/config/chair.yaml"/>
  <arg name="merge" default="false"/>           <!-- true: merge the scan topics into one first -->
  <arg name="map_update_interval" default="5.0"/>
  <arg name="map_file" default="slam_map"/>     <!-- base path for ~save_map -->
  <arg name="save_on_shutdown" default="false"/>
  <arg name="initial_map" default=""/>          <!-- map_server YAML or .wcmap to publish at start -->
  <arg name="publish_tf" default="true"/>
  <arg name="name" default="slam"/>
  <arg name="manager" default="slam_manager"/>
  <arg name="start_manager" default="true"/>    <!-- false: load into an existing manager -->

  <node if="$(arg start_manager)" pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager"
        output="screen" required="true"/>

  <node if="$(arg merge)" pkg="nodelet" type="nodelet" name="$(arg name)_laser_merger"
        args="load slam_plugins/LaserMerger $(arg manager)" output="screen">
    <rosparam param="input_topics" subst_value="true">$(arg scan_topics)</rosparam>
    <param name="output_topic" value="$(arg name)_merged_scan"/>
    <param name="unseen_bins" value="nan"/>
  </node>

  <node pkg="nodelet" type="nodelet" name="$(arg name)" args="load slam_plugins/Slam $(arg manager)" output="screen">
    <rosparam if="$(eval config != '')" command="load" file="$(arg config)"/>
    <param if="$(eval plugin != '')" name="plugin" value="$(arg plugin)"/>
    <rosparam unless="$(arg merge)" param="scan_topics" subst_value="true">$(arg scan_topics)</rosparam>
    <rosparam if="$(arg merge)" param="scan_topics" subst_value="true">[$(arg name)_merged_scan]</rosparam>
    <param name="map_update_interval" value="$(arg map_update_interval)"/>
    <param name="map_file" value="$(arg map_file)"/>
    <param name="save_on_shutdown" value="$(arg save_on_shutdown)"/>
    <param name="initial_map" value="$(arg initial_map)"/>
    <param name="publish_tf" value="$(arg publish_tf)"/>
  </node>
</launch>
