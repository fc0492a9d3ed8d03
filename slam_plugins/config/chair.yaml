# The live SLAM configuration of the chair, with its wheel odometry: the default of
# slam.launch and of wheelchair_launch's stack, sim and onboard launch files (a
# config:= / slam_config:= of your own replaces it). Keys as in any SLAM YAML
# (SlamConfig); only the running backend's section is read.
#
# likelihood_field: a prior towards the odometry's motion (1 cm, plus 20 % of the
# motion since the last estimate), so that a match cannot slide along a room or
# corridor whose walls fix only the other direction. In the small room, with its
# far wall at the edge of the 18 m range, SLAM slid up to 0.97 m along the room
# without it; with it, within 0.1 m in 9 runs (docs/slam_results.md, 2026-12-21).
# The lockstep benchmarks and the placement objective keep the backend's own
# defaults (no prior).
likelihood_field:
  odometry_sigma_xy: 0.01
