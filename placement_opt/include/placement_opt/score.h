#pragma once

#include <limits>
#include <string>
#include <vector>

namespace placement_opt {

// What one evaluation of a state gave: the objective (minimised), its 95%
// interval over the repeats, the metrics behind it, and whether it failed.
struct Score {
  double value = std::numeric_limits<double>::infinity();
  double ci95 = 0.0;       // half-width of the 95% interval of the mean over repeats
  double rpe_trans = std::numeric_limits<double>::quiet_NaN();    // m
  double rpe_rot_deg = std::numeric_limits<double>::quiet_NaN();
  double ate_rmse = std::numeric_limits<double>::quiet_NaN();     // m
  double wall_s = 0.0;
  int repeats = 0;
  std::vector<double> per_seed;  // the objective of each repeat, in seed order
  bool ok = false;
  std::string reason;  // why not ok (diverged, threw, ...)
};

}  // namespace placement_opt
