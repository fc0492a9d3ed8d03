<!-- The chair's hardware in a nodelet manager: <lidar>/scan per LiDAR (frame <lidar>_link),
     odom and odom -> base_link from the wheel encoders, cmd_vel and e_stop to the motors.
       roslaunch wheelchair_hw hw.launch lidar_device:=/dev/ttyUSB0 base_device:=/dev/ttyACM0
       roslaunch wheelchair_hw hw.launch config:=/path/hw.yaml   (several LiDARs, mounts: see
                                                                 src/ros/hw_config.h for the keys)
     backend:=hw_sim runs the same Hw nodelet on its sim driver backend (wheelchair_sim/SimBackend):
     the LiDAR and the base in a simulated world, in real time, through the same odometry,
     motor commander and watchdog as on the chair.
     backend:=sim starts the simulator's own nodelet (wheelchair_sim/Sim) instead: the same
     topics and tf on /clock, faster than real time if asked. -->
<launch>
  <arg name="backend" default="real"/>          <!-- real | hw_sim | sim -->
  <arg name="manager" default="hw_manager"/>
  <arg name="start_manager" default="true"/>    <!-- false: load into an existing manager -->
  <arg name="name" default="hw"/>
  <arg name="sensors" default=""/>              <!-- sensor YAML: the mounts (empty: at base_link) -->
  <arg name="model" default=""/>                <!-- chair model YAML (empty: the default chair) -->

  <!-- real: one LiDAR from these arguments, or everything from ~config. -->
  <arg name="config" default=""/>               <!-- YAML of the Hw parameters, loaded into ~ -->
  <!-- YAML text loaded into ~ after config, replacing single keys of it, e.g. the devices:
       overrides:="{base: {device: /dev/ttyACM1}}". Not the keys set by arguments here
       (roslaunch sets a node's param tags after its rosparam ones). -->
  <arg name="overrides" default=""/>
  <arg name="lidar" default="laser"/>
  <arg name="lidar_device" default="/dev/ttyUSB0"/>
  <arg name="lidar_model" default="A2M8"/>      <!-- A1 | A2M8 | A2M7 | A3: picks the baud rate -->
  <arg name="scan_mode" default="auto"/>        <!-- auto | standard | express | dense | ultra -->
  <arg name="beams" default="360"/>
  <arg name="base_backend" default="can"/>      <!-- can | none -->
  <arg name="base_transport" default="slcan"/>  <!-- slcan | socketcan -->
  <arg name="base_device" default="/dev/ttyACM0"/>
  <arg name="can_interface" default="can0"/>
  <arg name="signals" default="$(find wheelchair_hw)/config/can_signals.yaml"/>
  <arg name="ticks_per_rev" default="4096"/>
  <arg name="watchdog_timeout" default="0.25"/>
  <arg name="lcm_url" default="udpm://239.255.76.67:7667?ttl=0"/>  <!-- raw traffic on LCM; "" turns it off -->

  <!-- sim: passed to wheelchair_sim/launch/sim.launch; hw_sim: world, noise and seed to ~sim. -->
  <arg name="world" default="small_room"/>
  <arg name="rate_factor" default="1.0"/>
  <arg name="noise" default="thesis"/>          <!-- hw_sim: thesis | probabilistic | none -->
  <arg name="seed" default="1"/>

  <group if="$(eval backend == 'hw_sim')">
    <param name="use_sim_time" value="false"/>
    <node if="$(arg start_manager)" pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager"
          output="screen" required="true"/>
    <node pkg="nodelet" type="nodelet" name="$(arg name)" args="load wheelchair_hw/Hw $(arg manager)"
          output="screen">
      <param name="sensors" value="$(arg sensors)"/>
      <param name="model" value="$(arg model)"/>
      <param name="lcm_url" value="$(arg lcm_url)"/>
      <rosparam if="$(eval config == '')" param="lidars" subst_value="true">[$(arg lidar)]</rosparam>
      <param if="$(eval config == '')" name="$(arg lidar)/backend" value="sim"/>
      <param if="$(eval config == '')" name="$(arg lidar)/beams" value="$(arg beams)"/>
      <param if="$(eval config == '')" name="base/backend" value="sim"/>
      <param if="$(eval config == '')" name="base/ticks_per_rev" value="$(arg ticks_per_rev)"/>
      <param if="$(eval config == '')" name="base/watchdog_timeout" value="$(arg watchdog_timeout)"/>
      <param name="sim/world" value="$(arg world)"/>
      <param name="sim/noise" value="$(arg noise)"/>
      <param name="sim/seed" value="$(arg seed)"/>
      <rosparam if="$(eval config != '')" command="load" file="$(arg config)"/>
      <rosparam if="$(eval overrides != '')" subst_value="true">$(arg overrides)</rosparam>
    </node>
  </group>

  <group if="$(eval backend == 'real')">
    <param name="use_sim_time" value="false"/>
    <node if="$(arg start_manager)" pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager"
          output="screen" required="true"/>
    <node pkg="nodelet" type="nodelet" name="$(arg name)" args="load wheelchair_hw/Hw $(arg manager)"
          output="screen">
      <param name="sensors" value="$(arg sensors)"/>
      <param name="model" value="$(arg model)"/>
      <param name="base/signals" value="$(arg signals)"/>
      <param name="lcm_url" value="$(arg lcm_url)"/>
      <rosparam if="$(eval config == '')" param="lidars" subst_value="true">[$(arg lidar)]</rosparam>
      <param if="$(eval config == '')" name="$(arg lidar)/backend" value="rplidar"/>
      <param if="$(eval config == '')" name="$(arg lidar)/device" value="$(arg lidar_device)"/>
      <param if="$(eval config == '')" name="$(arg lidar)/model" value="$(arg lidar_model)"/>
      <param if="$(eval config == '')" name="$(arg lidar)/scan_mode" value="$(arg scan_mode)"/>
      <param if="$(eval config == '')" name="$(arg lidar)/beams" value="$(arg beams)"/>
      <param if="$(eval config == '')" name="base/backend" value="$(arg base_backend)"/>
      <param if="$(eval config == '')" name="base/transport" value="$(arg base_transport)"/>
      <param if="$(eval config == '')" name="base/device" value="$(arg base_device)"/>
      <param if="$(eval config == '')" name="base/interface" value="$(arg can_interface)"/>
      <param if="$(eval config == '')" name="base/ticks_per_rev" value="$(arg ticks_per_rev)"/>
      <param if="$(eval config == '')" name="base/watchdog_timeout" value="$(arg watchdog_timeout)"/>
      <rosparam if="$(eval config != '')" command="load" file="$(arg config)"/>
      <rosparam if="$(eval overrides != '')" subst_value="true">$(arg overrides)</rosparam>
    </node>
  </group>

  <include if="$(eval backend == 'sim')" file="$(find wheelchair_sim)/launch/sim.launch">
    <arg name="world" value="$(arg world)"/>
    <arg name="sensors" value="$(arg sensors)"/>
    <arg name="model" value="$(arg model)"/>
    <arg name="rate_factor" value="$(arg rate_factor)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="start_manager" value="$(arg start_manager)"/>
  </include>
</launch>
