<library path="lib/libplacement_opt_nodelets">
  <class name="placement_opt/Optimiser" type="placement_opt::OptimiserNodelet" base_class_type="nodelet::Nodelet">
    <description>
      Runs an optimisation (~config, an optimisation YAML; ~out_dir, resumable) in a thread
      of its own: publishes ~progress (JSON lines), ~best_markers (the chair and the best
      placement so far, for rviz) and ~done (latched, true once the report files are written).
    </description>
  </class>
</library>
