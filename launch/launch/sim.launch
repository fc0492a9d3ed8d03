<!-- The whole stack in simulation, in one nodelet manager (scans pass between nodelets without
     copies): the simulated chair (wheelchair_sim/Sim on /clock), SLAM (slam_plugins/Slam),
     navigation (wheelchair_nav/MoveBase) and, with explore:=true, frontier exploration.
       roslaunch wheelchair_launch sim.launch world:=intel sensors:=/path/sensors.yaml explore:=true
       roslaunch wheelchair_launch sim.launch rviz:=true        (then 2D Nav Goal in rviz)
     With several LiDARs, list their scan topics: scan_topics:="[front/scan, back/scan]". -->
<launch>
  <arg name="world" default="small_room"/>
  <arg name="sensors" default=""/>             <!-- sensor YAML; empty: the default front LiDAR -->
  <arg name="model" default=""/>               <!-- chair model YAML; empty: the default chair -->
  <arg name="scan_topics" default="[laser/scan]"/>
  <arg name="slam" default="likelihood_field"/>  <!-- any slam_plugins backend -->
  <arg name="slam_config" default="$(find slam_plugins)/config/chair.yaml"/>  <!-- SLAM YAML (SlamConfig keys) -->
  <arg name="merge" default="false"/>          <!-- true: merge the scans into one before SLAM -->
  <arg name="planner" default="ompl"/>         <!-- ompl | grid -->
  <arg name="explore" default="false"/>
  <arg name="explore_time_limit" default="0"/>
  <arg name="rate_factor" default="1.0"/>      <!-- 1 real time, N N x, 0 as fast as possible -->
  <arg name="seed" default="1"/>
  <arg name="noise" default="thesis"/>
  <arg name="circuit" default=""/>             <!-- set: the simulator drives it (cmd_vel ignored) -->
  <arg name="rviz" default="false"/>
  <arg name="teleop" default="false"/>         <!-- keyboard teleop in this terminal -->
  <arg name="manager" default="wheelchair_manager"/>

  <include file="$(find wheelchair_sim)/launch/sim.launch">
    <arg name="world" value="$(arg world)"/>
    <arg name="sensors" value="$(arg sensors)"/>
    <arg name="model" value="$(arg model)"/>
    <arg name="rate_factor" value="$(arg rate_factor)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="noise" value="$(arg noise)"/>
    <arg name="circuit" value="$(arg circuit)"/>
    <arg name="use_sim_time" value="true"/>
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
    <arg name="manager" value="$(arg manager)"/>
  </include>
  <include if="$(arg rviz)" file="$(find wheelchair_launch)/launch/teleop_rviz.launch">
    <arg name="teleop" value="$(arg teleop)"/>
  </include>
  <include if="$(eval teleop and not rviz)" file="$(find wheelchair_launch)/launch/teleop_rviz.launch">
    <arg name="rviz" value="false"/>
  </include>
</launch>
