<library path="lib/libslam_nodelets">
  <class name="slam_plugins/Slam" type="slam_plugins::SlamNodelet" base_class_type="nodelet::Nodelet">
    <description>
      Any SLAM backend (pluginlib slam_plugins::SlamBackend, ~plugin) on one or more
      LaserScan topics with odometry from tf: publishes map -> odom, /map, ~pose and
      ~path; saves maps (~save_map) as map_server YAML + PGM and the native .wcmap.
    </description>
  </class>
  <class name="slam_plugins/LaserMerger" type="slam_plugins::LaserMergerNodelet" base_class_type="nodelet::Nodelet">
    <description>
      Merges N LaserScan topics into one virtual LaserScan in the base frame, binned by
      angle (nearest range per bin), motion-compensated with odometry; never waits for a
      silent input.
    </description>
  </class>
</library>
