# The dissertation's small room (mission.md, "Optimisation circuit"): a plain
# 20 x 8 m room. Interior x in [-10, 10], y in [-4, 4]; walls 0.1 m thick
# outside the interior, 2.5 m tall. Built as the 2D map small_room.yaml/.pgm:
#   make_world --description small_room.world.yaml --out-dir DIR --2d
name: small_room
resolution: 0.05
start: [-6.0, 0.0, 0.0]
solids:
  - {type: box, name: wall_south, min: [-10.1, -4.1, 0.0], max: [10.1, -4.0, 2.5]}
  - {type: box, name: wall_north, min: [-10.1, 4.0, 0.0], max: [10.1, 4.1, 2.5]}
  - {type: box, name: wall_west, min: [-10.1, -4.0, 0.0], max: [-10.0, 4.0, 2.5]}
  - {type: box, name: wall_east, min: [10.0, -4.0, 0.0], max: [10.1, 4.0, 2.5]}
