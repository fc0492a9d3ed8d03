#pragma once

// For optimiser tests: a cheap objective with a known optimum on the grid of
// use case 1's space, (s, yaw, fov) = (0.4, 0, 120), shaped like the real
// one (smooth with small ripples, so it has local minima).
#include <cmath>

#include "placement_opt/placement_state.h"
#include "placement_opt/score.h"

namespace placement_opt {
namespace testing {

inline Score analyticScore(const PlacementState& state) {
  Score s;
  double value = 0.0;
  for (const SensorGene& g : state.sensors) {
    const double ds = g.s - 0.4, dyaw = (g.yaw_deg - 0.0) / 90.0, dfov = (g.fov_deg - 120.0) / 70.0;
    value += 10.0 * ds * ds + 4.0 * dyaw * dyaw + 2.0 * dfov * dfov + 0.05 * std::sin(7.0 * g.s) * std::sin(7.0 * g.s);
  }
  s.value = value;
  s.ok = true;
  s.repeats = 1;
  s.per_seed = {value};
  return s;
}

}  // namespace testing
}  // namespace placement_opt
