# A 6-evaluation optimisation for the Optimiser nodelet's rostest
# (optimiser_nodelet.test): one sensor, perimeter and orientation free,
# FOV and range fixed; one hill-climber restart in the small room.
description: "rostest: one sensor, 6 evaluations"
space:
  sensors: 1
  perimeter: true
  orientation: true
  fov: {fixed: 180}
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
  restarts: 1
  seed: 1
budget: 6
threshold: 13
