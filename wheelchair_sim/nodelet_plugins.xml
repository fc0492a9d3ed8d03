<library path="lib/libwheelchair_sim_nodelet">
  <class name="wheelchair_sim/Sim" type="wheelchair_sim::SimNodelet" base_class_type="nodelet::Nodelet">
    <description>
      The lockstep wheelchair simulator: publishes /clock, one LaserScan topic per
      sensor, odom, ground_truth and tf; follows cmd_vel or drives a circuit.
    </description>
  </class>
</library>
