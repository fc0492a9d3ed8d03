<!-- Navigation as separate parts, each a nodelet: wheelchair_nav/Costmap (map + scans ->
     costmap), wheelchair_nav/GlobalPlanner (costmap -> plan; ~goal and the
     nav_msgs/GetPlan service ~make_plan), wheelchair_nav/Controller (plan -> cmd_vel).
     MoveBase (move_base.launch) is the same cores in one nodelet, with recovery and the
     move_base action; run one or the other, not both (both drive cmd_vel).
       roslaunch wheelchair_nav nav_parts.launch
       rostopic pub -1 /global_planner/goal geometry_msgs/PoseStamped '{header: {frame_id: map}, pose: {position: {x: 3}, orientation: {w: 1}}}' -->
<launch>
  <arg name="planner" default="ompl"/>              <!-- ompl | grid -->
  <arg name="allow_unknown" default="false"/>
  <arg name="scan_topics" default="[laser/scan]"/>
  <arg name="manager" default="nav_manager"/>
  <arg name="start_manager" default="true"/>        <!-- false: load into an existing manager -->
  <arg name="controller_costmap" default="costmap"/> <!-- the costmap topic the controller checks its arcs on -->

  <node if="$(arg start_manager)" pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen"/>
  <node pkg="nodelet" type="nodelet" name="costmap" args="load wheelchair_nav/Costmap $(arg manager)" output="screen">
    <rosparam param="scan_topics" subst_value="true">$(arg scan_topics)</rosparam>
  </node>
  <node pkg="nodelet" type="nodelet" name="global_planner" args="load wheelchair_nav/GlobalPlanner $(arg manager)"
        output="screen">
    <param name="planner" value="$(arg planner)"/>
    <param name="allow_unknown" value="$(arg allow_unknown)"/>
  </node>
  <node pkg="nodelet" type="nodelet" name="controller" args="load wheelchair_nav/Controller $(arg manager)"
        output="screen">
    <remap from="costmap" to="$(arg controller_costmap)"/>
  </node>
</launch>
