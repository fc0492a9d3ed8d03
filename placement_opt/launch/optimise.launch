<!-- An optimisation (the `optimise` tool's) as the Optimiser nodelet in a manager:
     ~progress (JSON lines), ~best_markers (the chair and the best placement so far,
     in frame_id) and ~done (latched); the store and the report go to out_dir, and
     starting again on the same out_dir resumes.
     roslaunch placement_opt optimise.launch config:=$(rospack find placement_opt)/config/use_case_1.yaml out_dir:=/tmp/uc1 rviz:=true -->
<launch>
  <arg name="config"/>                  <!-- an optimisation YAML (placement_opt/config/use_case_*.yaml) -->
  <arg name="out_dir"/>                 <!-- the output folder -->
  <arg name="budget" default="0"/>      <!-- evaluations per optimiser; 0: the config's -->
  <arg name="workers" default="1"/>     <!-- evaluations in parallel; results do not depend on it -->
  <arg name="frame_id" default="base_link"/>
  <arg name="name" default="optimiser"/>
  <arg name="manager" default="optimiser_manager"/>
  <arg name="start_manager" default="true"/>  <!-- false: load into an existing manager -->
  <arg name="rviz" default="false"/>

  <node if="$(arg start_manager)" pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager"
        output="screen" required="true"/>

  <node pkg="nodelet" type="nodelet" name="$(arg name)" args="load placement_opt/Optimiser $(arg manager)"
        output="screen">
    <param name="config" type="str" value="$(arg config)"/>
    <param name="out_dir" type="str" value="$(arg out_dir)"/>
    <param name="budget" type="int" value="$(arg budget)"/>
    <param name="workers" type="int" value="$(arg workers)"/>
    <param name="frame_id" type="str" value="$(arg frame_id)"/>
  </node>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="optimiser_rviz"
        args="-d $(find placement_opt)/launch/optimise.rviz -f $(arg frame_id)">
    <remap from="/optimiser/best_markers" to="$(arg name)/best_markers"/>  <!-- optimise.rviz names /optimiser -->
  </node>
</launch>
