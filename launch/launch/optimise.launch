<!-- A placement optimisation as the placement_opt/Optimiser nodelet, with rviz showing the best
     placement on the chair as it improves.
       roslaunch wheelchair_launch optimise.launch config:=$(rospack find placement_opt)/config/use_case_1.yaml out_dir:=/tmp/uc1 -->
<launch>
  <arg name="config"/>
  <arg name="out_dir"/>
  <arg name="budget" default="0"/>
  <arg name="workers" default="2"/>
  <arg name="rviz" default="true"/>
  <arg name="name" default="optimiser"/>             <!-- the nodelet: ~progress, ~best_markers, ~done -->
  <arg name="manager" default="optimiser_manager"/>
  <include file="$(find placement_opt)/launch/optimise.launch">
    <arg name="config" value="$(arg config)"/>
    <arg name="out_dir" value="$(arg out_dir)"/>
    <arg name="budget" value="$(arg budget)"/>
    <arg name="workers" value="$(arg workers)"/>
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="name" value="$(arg name)"/>
    <arg name="manager" value="$(arg manager)"/>
  </include>
</launch>
