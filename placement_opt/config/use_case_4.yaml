# The dissertation's use case 4 (section 5.2.4): two sensors; perimeter, orientation and FOV limited to 120 deg, range 20 m.
# It ran the hill-climber 95 times; a score below 13 (eq. 4.11, m) counted as good.
description: "Use case 4: two sensors; perimeter, orientation and FOV limited to 120 deg, range 20 m"
space:
  sensors: 2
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
  restarts: 95
  seed: 1
budget: 13300
threshold: 13
