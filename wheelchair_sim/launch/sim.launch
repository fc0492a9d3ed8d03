<!-- The simulated wheelchair in a nodelet manager: /clock, <sensor>/scan, odom,
     ground_truth, tf; follows cmd_vel (or drives ~circuit when given).
     roslaunch wheelchair_sim sim.launch world:=small_room sensors:=/path/sensors.yaml rate_factor:=2 -->
<launch>
  <arg name="world" default="small_room"/>
  <arg name="sensors" default=""/>  <!-- empty: the default sensor -->
  <arg name="model" default=""/>    <!-- empty: the default chair -->
  <arg name="rate_factor" default="1.0"/>  <!-- 1 real time, N N x, 0 as fast as possible -->
  <arg name="seed" default="1"/>
  <arg name="noise" default="thesis"/>
  <arg name="circuit" default=""/>  <!-- empty: follow cmd_vel -->
  <arg name="use_sim_time" default="true"/>
  <arg name="manager" default="sim_manager"/>
  <arg name="start_manager" default="true"/>  <!-- false: load into an existing manager -->

  <param name="use_sim_time" value="$(arg use_sim_time)"/>

  <!-- The chair with these sensors (write_urdf is told about sensors and model only when given). -->
  <param name="robot_description" command="$(eval ('rosrun wheelchair_hw write_urdf'
      + ((' --sensors ' + arg('sensors')) if arg('sensors') else '')
      + ((' --model ' + arg('model')) if arg('model') else '')))"/>

  <node if="$(arg start_manager)" pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager"
        output="screen" required="true"/>

  <node pkg="nodelet" type="nodelet" name="sim" args="load wheelchair_sim/Sim $(arg manager)" output="screen">
    <param name="world" value="$(arg world)"/>
    <param name="sensors" value="$(arg sensors)"/>
    <param name="model" value="$(arg model)"/>
    <param name="rate_factor" value="$(arg rate_factor)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="noise" value="$(arg noise)"/>
    <param name="circuit" value="$(arg circuit)"/>
    <param name="publish_clock" value="true"/>
  </node>
</launch>
