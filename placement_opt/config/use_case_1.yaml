# The dissertation's use case 1 (section 5.2.1): one sensor; perimeter, orientation and FOV free, range 20 m.
# It ran the hill-climber 70 times; a score below 13 (eq. 4.11, m) counted as good.
description: "Use case 1: one sensor; perimeter, orientation and FOV free, range 20 m"
space:
  sensors: 1
  perimeter: true        # s in [0, 3.22) m, steps of 0.1 m (Tables 4.1/4.2)
  orientation: true      # within the side's limits, steps of 10 deg
  fov: {min: 40, max: 180, step: 10}
  range: {fixed: 20}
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
  restarts: 70
  seed: 1
budget: 4200
threshold: 13
