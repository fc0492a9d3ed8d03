# The dissertation's use case 6 (section 5.2.6): two sensors; perimeter, orientation, FOV and range free.
# It ran the hill-climber 81 times; a score below 13 (eq. 4.11, m) counted as good.
description: "Use case 6: two sensors; perimeter, orientation, FOV and range free"
space:
  sensors: 2
  perimeter: true        # s in [0, 3.22) m, steps of 0.1 m (Tables 4.1/4.2)
  orientation: true      # within the side's limits, steps of 10 deg
  fov: {min: 40, max: 180, step: 10}
  range: {min: 4, max: 20, step: 2}
objective:
  worlds: [small_room]
  circuits: [back_and_forth]
  metric: eq4_11
  repeats: 1
  seed: 1
slam:
  plugin: likelihood_field
optimiser:
  name: hill_climber
  restarts: 81
  seed: 1
budget: 11340
threshold: 13
