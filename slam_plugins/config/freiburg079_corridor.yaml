# A simulated drive for slam_compare: along the Freiburg 079 corridor (which
# runs slightly askew in the radish-built map) to its east end, back past the
# start to its west end, and back to the start: the return trip revisits the
# whole corridor, material for loop closure. About 48 m.
type: waypoints
name: freiburg079_corridor
waypoints: [[0.0, -0.35], [8.0, -0.95], [-12.0, 0.55]]
loops: 1
closed: true
speed: 0.4
