<library path="lib/libwheelchair_sim_driver_backend">
  <class name="wheelchair_sim/SimBackend" type="wheelchair_sim::SimDriverBackend"
         base_class_type="wheelchair_hw::DriverBackend">
    <description>
      The simulator behind the Hw nodelet's LiDAR and base interfaces, in real time:
      ray-cast scans from the world, wheel encoder ticks from the simulated odometry,
      wheel commands to the simulated drive (~sim/world, noise, seed, x, y, yaw, tick,
      range_noise).
    </description>
  </class>
</library>
