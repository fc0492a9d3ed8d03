<library path="lib/libwheelchair_hw_nodelet">
  <class name="wheelchair_hw/Hw" type="wheelchair_hw::HwNodelet" base_class_type="nodelet::Nodelet">
    <description>
      The chair's hardware: one LaserScan topic per LiDAR (rplidar, replay or sim
      backend), odom and odom -> base_link from the wheel encoders (CAN, replay or
      sim), cmd_vel to the motors through the velocity limits and the 0.25 s
      watchdog, e_stop.
    </description>
  </class>
</library>
