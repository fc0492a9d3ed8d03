# The dissertation's use case 3 (section 5.2.3): one sensor; perimeter, orientation and FOV limited to 120 deg, range 20 m.
# It ran the hill-climber 110 times; a score below 13 (eq. 4.11, m) counted as good.
description: "Use case 3: one sensor; perimeter, orientation and FOV limited to 120 deg, range 20 m"
space:
  sensors: 1
  perimeter: true        # s in [0, 3.22) m, steps of 0.1 m (Tables 4.1/4.2)
  orientation: true      # within the side's limits, steps of 10 deg
  fov: {min: 40, max: 120, step: 10}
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
  restarts: 110
  seed: 1
budget: 6600
threshold: 13
