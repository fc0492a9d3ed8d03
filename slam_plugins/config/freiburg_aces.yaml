# Per-dataset SLAM settings for the Freiburg ACES bag (aces.sort.bag), used by
# `slam_compare --dataset-config aces=slam_plugins/config/freiburg_aces.yaml`
# (docs/slam_results.md). Only the likelihood_field section differs from the
# defaults; every other backend runs with its defaults.
#
# likelihood_field: no rotation search around the odometry heading (ACES's
# odometry heading is good enough for a local match, and the search sometimes
# picks a wrong heading at a corridor crossing) and up to 30 match iterations.
# Measured (relation error, mean): defaults 0.068 m; this 0.041 m. Fragile:
# ACES's error is dominated by its long relations (drift over 100-800 s), and
# neighbouring settings give 0.046-0.23 m (max_iterations 25: 0.056, 60: 0.060;
# rotation_search 0 alone: 0.046). The same settings are worse on Intel
# (0.151 vs 0.096 m) and MIT CSAIL (0.038 vs 0.029 m), so they are not defaults.
likelihood_field:
  rotation_search: 0.0
  max_iterations: 30
