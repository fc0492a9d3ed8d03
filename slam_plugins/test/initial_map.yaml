# An 8 x 6 cell room for slam_nodelet.test's ~initial_map check.
image: initial_map.pgm
resolution: 0.25
origin: [-1.0, -0.75, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
