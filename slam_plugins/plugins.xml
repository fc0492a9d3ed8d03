<library path="lib/libslam_backend_plugins">
  <class name="slam_plugins/likelihood_field" type="slam_plugins::LikelihoodFieldSlam"
         base_class_type="slam_plugins::SlamBackend">
    <description>Online SLAM with a likelihood field kept up to date as the map grows (LaMa 2D / Hector style).</description>
  </class>
  <class name="slam_plugins/particle_filter" type="slam_plugins::ParticleFilterSlam"
         base_class_type="slam_plugins::SlamBackend">
    <description>Rao-Blackwellised particle filter SLAM with a scan-matched proposal, selective resampling and copy-on-write maps (GMapping / LaMa PF style).</description>
  </class>
  <class name="slam_plugins/graph" type="slam_plugins::GraphSlam"
         base_class_type="slam_plugins::SlamBackend">
    <description>Pose-graph SLAM: scan-to-submap matching, branch-and-bound loop closure, Ceres pose-graph optimisation with a robust loss (Cartographer / Karto / SLAM Toolbox style).</description>
  </class>
  <class name="slam_plugins/mrpt_icp" type="slam_plugins::MrptIcpSlam"
         base_class_type="slam_plugins::SlamBackend">
    <description>Baseline: MRPT 2's CMetricMapBuilderICP (ICP against a points map, plus an occupancy grid); library slam_mrpt.</description>
  </class>
  <class name="slam_plugins/mrpt_rbpf" type="slam_plugins::MrptRbpfSlam"
         base_class_type="slam_plugins::SlamBackend">
    <description>Baseline: MRPT 2's CMetricMapBuilderRBPF (Rao-Blackwellised particle filter on occupancy grids, ICP-based proposal); library slam_mrpt.</description>
  </class>
</library>
