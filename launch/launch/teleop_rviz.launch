<!-- rviz with the shipped configuration (chair model, scans, SLAM map, costmap, paths, placement
     markers; 2D Nav Goal sends move_base_simple/goal) and the keyboard teleop in an xterm, whose
     dead-man timeout stops the chair when no key has been pressed for `deadman` seconds.
       roslaunch wheelchair_launch teleop_rviz.launch            (beside sim.launch or onboard.launch)
       roslaunch wheelchair_launch teleop_rviz.launch teleop:=false
     On another machine than the chair: ROS_MASTER_URI=http://chair:11311, and the chair started
     with ros_hostname:=chair. -->
<launch>
  <arg name="rviz" default="true"/>
  <arg name="config" default="$(find wheelchair_launch)/config/wheelchair.rviz"/>
  <arg name="teleop" default="true"/>
  <arg name="deadman" default="0.6"/>           <!-- s without a key before the chair stops -->
  <arg name="max_linear" default="0.4"/>
  <arg name="max_angular" default="0.3"/>
  <arg name="terminal" default="xterm -e"/>     <!-- the teleop reads keys from a terminal -->

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(arg config)"/>
  <node if="$(arg teleop)" pkg="wheelchair_launch" type="keyboard_teleop" name="keyboard_teleop"
        launch-prefix="$(arg terminal)" output="screen">
    <param name="deadman" value="$(arg deadman)"/>
    <param name="max_linear" value="$(arg max_linear)"/>
    <param name="max_angular" value="$(arg max_angular)"/>
  </node>
</launch>
