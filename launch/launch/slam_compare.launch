<!-- The dissertation's first phase: every SLAM backend explores Freiburg 079, Intel and ACES and
     maps one recorded route (wheelchair_nav's slam_compare); the report goes to out/report.md.
       roslaunch wheelchair_launch slam_compare.launch out:=/tmp/slam_compare
       roslaunch wheelchair_launch slam_compare.launch out:=/tmp/sc worlds:=intel backends:=particle_filter,graph -->
<launch>
  <arg name="out"/>
  <arg name="worlds" default="freiburg079,intel,aces"/>
  <arg name="backends" default="likelihood_field,particle_filter,graph,mrpt_icp,mrpt_rbpf"/>
  <arg name="jobs" default="2"/>
  <node pkg="wheelchair_nav" type="slam_compare" name="slam_compare" required="true" output="screen"
        args="--out $(arg out) --worlds $(arg worlds) --backends $(arg backends) --jobs $(arg jobs)"/>
</launch>
