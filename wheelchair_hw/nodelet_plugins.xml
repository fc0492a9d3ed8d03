<library path="lib/libwheelchair_hw_nodelet">
  <class name="wheelchair_hw/Hw" type="wheelchair_hw::HwNodelet" base_class_type="nodelet::Nodelet">
    <description>
      The real chair: one LaserScan topic per LiDAR (rplidar backend), odom and
      odom -> base_link from the CAN wheel encoders, cmd_vel to the motors through
      the velocity limits and the 0.25 s watchdog, e_stop. The simulator publishes
      the same topics from its own nodelet, wheelchair_sim/Sim.
    </description>
  </class>
</library>
