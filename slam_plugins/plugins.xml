<library path="lib/libslam_backend_plugins">
  <class name="slam_plugins/likelihood_field" type="slam_plugins::LikelihoodFieldSlam"
         base_class_type="slam_plugins::SlamBackend">
    <description>Online SLAM with a likelihood field kept up to date as the map grows (LaMa 2D / Hector style).</description>
  </class>
</library>
