<!-- The wheelchair's navigation: wheelchair_nav/MoveBase on the SLAM map, scans and tf,
     and with explore:=true the wheelchair_nav/Explore nodelet sending it frontier goals.
       roslaunch wheelchair_nav move_base.launch                  (goals: move_base_simple/goal, MoveBase action)
       roslaunch wheelchair_nav move_base.launch explore:=true    (frontier exploration; status on /explore/status) -->
<launch>
  <arg name="planner" default="ompl"/>              <!-- ompl | grid -->
  <arg name="explore" default="false"/>
  <arg name="explore_time_limit" default="0"/>      <!-- s; 0: until no frontier is left -->
  <arg name="explore_view_gain" default="0.3"/>     <!-- per m2 of unknown space a goal shows; 0: explore_lite's choice -->
  <arg name="scan_topics" default="[laser/scan]"/>
  <arg name="manager" default="nav_manager"/>
  <arg name="start_manager" default="true"/>        <!-- false: load into an existing manager -->
  <arg name="name" default="move_base"/>

  <node if="$(arg start_manager)" pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen"/>
  <node pkg="nodelet" type="nodelet" name="$(arg name)" args="load wheelchair_nav/MoveBase $(arg manager)" output="screen">
    <param name="planner" value="$(arg planner)"/>
    <!-- exploration goals lie at the edge of the known map -->
    <param name="allow_unknown" value="$(arg explore)"/>
    <rosparam param="scan_topics" subst_value="true">$(arg scan_topics)</rosparam>
  </node>
  <node if="$(arg explore)" pkg="nodelet" type="nodelet" name="explore" args="load wheelchair_nav/Explore $(arg manager)"
        output="screen">
    <param name="time_limit" value="$(arg explore_time_limit)"/>
    <param name="view_gain_scale" value="$(arg explore_view_gain)"/>
    <rosparam param="scan_topics" subst_value="true">$(arg scan_topics)</rosparam>
    <remap from="move_base" to="$(arg name)"/>
  </node>
</launch>
