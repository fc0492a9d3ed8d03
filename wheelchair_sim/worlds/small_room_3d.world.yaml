# The small room (small_room.world.yaml) furnished, so that the LiDAR's height
# matters: at 0.24 m a sensor sees table and chair legs, the bench and the
# half wall; at 0.5 m the bench is gone; at 0.8 m the table tops and seats are
# gone too; at 1.2 m only the walls, shelves, cabinets and the wall cupboard.
# Built as the OctoMap small_room_3d.bt only (no small_room_3d.yaml, which the
# world loader would pick first):
#   make_world --description small_room_3d.world.yaml --out-dir DIR --3d
#
# The default circuit drives along y = 0 between x = -6 and x = 6 and turns in
# place at both ends; the chair's footprint is x in [-0.5, 0.7], y in
# [-0.325, 0.325] about its pose. Everything keeps |y| >= 1.3 for x in
# [-7.5, 7.5], so that corridor is free at every height.
#
# Chairs are small tables (seat at 0.45 m, 4 cm legs) plus a backrest box.
name: small_room_3d
resolution: 0.05
start: [-6.0, 0.0, 0.0]
solids:
  # Walls, as in small_room.
  - {type: box, name: wall_south, min: [-10.1, -4.1, 0.0], max: [10.1, -4.0, 2.5]}
  - {type: box, name: wall_north, min: [-10.1, 4.0, 0.0], max: [10.1, 4.1, 2.5]}
  - {type: box, name: wall_west, min: [-10.1, -4.0, 0.0], max: [-10.0, 4.0, 2.5]}
  - {type: box, name: wall_east, min: [10.0, -4.0, 0.0], max: [10.1, 4.0, 2.5]}

  # North side (y > 0): dining table with three chairs, bench, sideboard, shelves.
  - {type: table, name: dining_table, centre: [-3.0, 2.6], size: [1.6, 0.9]}
  - {type: table, name: dining_chair_1, centre: [-3.4, 1.9], size: [0.4, 0.4],
     height: 0.45, leg_size: 0.04}
  - {type: box, name: dining_chair_1_back, min: [-3.6, 1.7, 0.45], max: [-3.2, 1.75, 0.9]}
  - {type: table, name: dining_chair_2, centre: [-2.6, 1.9], size: [0.4, 0.4],
     height: 0.45, leg_size: 0.04}
  - {type: box, name: dining_chair_2_back, min: [-2.8, 1.7, 0.45], max: [-2.4, 1.75, 0.9]}
  - {type: table, name: dining_chair_3, centre: [-3.0, 3.3], size: [0.4, 0.4],
     height: 0.45, leg_size: 0.04}
  - {type: box, name: dining_chair_3_back, min: [-3.2, 3.45, 0.45], max: [-2.8, 3.5, 0.9]}
  - {type: box, name: bench, min: [0.5, 1.6, 0.0], max: [2.5, 2.0, 0.45]}
  - {type: box, name: sideboard, min: [-1.0, 3.55, 0.0], max: [0.6, 4.0, 0.9]}
  - {type: box, name: bookshelf_north, min: [4.0, 3.6, 0.0], max: [6.0, 4.0, 1.8]}
  - {type: box, name: wall_cupboard, min: [6.5, 3.65, 1.0], max: [7.5, 4.0, 1.6]}
  - {type: box, name: cabinet_north, min: [-8.0, 3.5, 0.0], max: [-6.8, 4.0, 1.8]}

  # South side (y < 0): half-height partition, desk and chair, coffee table, storage.
  - {type: box, name: half_wall, min: [-5.0, -2.0, 0.0], max: [-1.0, -1.9, 0.9]}
  - {type: table, name: desk, centre: [3.0, -3.3], size: [1.4, 0.7]}
  - {type: table, name: desk_chair, centre: [3.0, -2.6], size: [0.4, 0.4],
     height: 0.45, leg_size: 0.04}
  - {type: box, name: desk_chair_back, min: [2.8, -2.45, 0.45], max: [3.2, -2.4, 0.9]}
  - {type: table, name: coffee_table, centre: [6.0, -2.5], size: [1.0, 0.6], height: 0.45}
  - {type: box, name: wardrobe, min: [8.5, -4.0, 0.0], max: [10.0, -3.4, 1.8]}
  - {type: box, name: shelf_south, min: [-9.0, -4.0, 0.0], max: [-7.0, -3.6, 1.8]}

  # The ends, beyond the turning points: a cabinet before the east wall and a
  # radiator on the west wall (0.15 m to 0.75 m above the floor).
  - {type: box, name: end_cabinet, min: [9.5, -0.6, 0.0], max: [10.0, 0.6, 1.0]}
  - {type: box, name: radiator, min: [-10.0, -1.0, 0.15], max: [-9.9, 1.0, 0.75]}
